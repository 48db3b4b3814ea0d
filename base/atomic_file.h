// Writing an output file so that it either appears whole or not at all.
//
// `AtomicFile` writes to a temporary file beside the destination and, on
// `Commit()`, flushes it, fsyncs it and renames it over the destination. If it
// is destroyed without `Commit()` (an error was thrown, the process was
// killed) the destination is untouched and the temporary file is removed
// (also on SIGINT, SIGTERM and SIGHUP: base/signal_cleanup.h; after SIGKILL
// it is left as a hidden ".name.tmp.*" file, never as the destination
// itself).
//
// The destination is checked first (base/output_checks.h): an existing one
// must be a regular file with one link that is none of the command's inputs.
// The replacement keeps the replaced file's permission bits (and, where
// allowed, its owner and group). The path "-" writes to standard output,
// directly (Commit flushes it and reports a write error).
#ifndef NULLSPACE_BASE_ATOMIC_FILE_H_
#define NULLSPACE_BASE_ATOMIC_FILE_H_

#include <fstream>
#include <string>
#include <vector>

namespace nullspace {

class AtomicFile {
 public:
  // Throws InputError naming `path` when it is refused (see above) or the
  // temporary file cannot be made. `inputs` are the files the command reads.
  explicit AtomicFile(const std::string& path,
                      const std::vector<std::string>& inputs = {});
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  std::ostream& stream() { return *out_; }
  // Finish, then Publish. Throws InputError on any failure.
  void Commit();
  // Flushes, checks and fsyncs the temporary file (OutputSet: all files are
  // finished before any is published). Throws InputError.
  void Finish();
  // Renames the finished temporary file over the destination.
  void Publish();

  const std::string& path() const { return path_; }
  bool is_standard_output() const { return temporary_path_.empty(); }

 private:
  std::string path_;
  std::string temporary_path_;  // empty for standard output
  std::ofstream stream_;
  std::ostream* out_ = &stream_;
  int cleanup_slot_ = -1;  // base/signal_cleanup.h
  bool finished_ = false;
  bool committed_ = false;
};

// Writes `contents` to `path` atomically.
void WriteFileAtomically(const std::string& path, const std::string& contents,
                         const std::vector<std::string>& inputs = {});

// Reads a whole file ("-": standard input); throws InputError naming `path`
// if it cannot be read.
// Refuses files larger than `max_bytes`.
std::string ReadWholeFile(const std::string& path,
                          size_t max_bytes = size_t{1} << 32);

// ReadWholeFile for text formats (JSON, YAML): also refuses, as soon as it is
// read, a NUL byte, so binary input (/dev/zero, an image) fails at once.
std::string ReadWholeTextFile(const std::string& path,
                              size_t max_bytes = size_t{1} << 32);

}  // namespace nullspace

#endif  // NULLSPACE_BASE_ATOMIC_FILE_H_
