// Checks on the paths a command writes to, made before it does any work
// (docs/interface.md, "Outputs"):
//   - "-" is standard output (and, for inputs, standard input);
//   - a path containing a NUL byte (a YAML "\0" escape) is refused: the system
//     would see only the part before it and write another file;
//   - an existing output must be a regular file: devices, FIFOs, sockets,
//     folders and symbolic links are refused rather than replaced;
//   - an existing output with several hard links is refused: replacing it
//     would leave the other names with the old contents;
//   - an output that is one of the command's inputs (the same device and
//     inode, however it is spelt) is refused.
#ifndef NULLSPACE_BASE_OUTPUT_CHECKS_H_
#define NULLSPACE_BASE_OUTPUT_CHECKS_H_

#include <sys/stat.h>

#include <string>
#include <vector>

namespace nullspace::internal {

// "-": standard output for an output, standard input for an input.
inline bool IsStandardStream(const std::string& path) { return path == "-"; }

// `path` with a NUL byte shown as "\0", for messages.
std::string PrintablePath(const std::string& path);

// Throws InputError when `path` is empty or contains a NUL byte.
void CheckPathText(const std::string& path);

// Applies every check above to the output `path` ("-" passes) against the
// files the command reads (`inputs`; "-" is standard input, missing ones are
// skipped). Returns true and fills `*existing` when the output exists.
bool CheckOutputPath(const std::string& path,
                     const std::vector<std::string>& inputs,
                     struct stat* existing);

}  // namespace nullspace::internal

#endif  // NULLSPACE_BASE_OUTPUT_CHECKS_H_
