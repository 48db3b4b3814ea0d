// Writing an output file so that it either appears whole or not at all.
//
// `AtomicFile` writes to a temporary file beside the destination and, on
// `Commit()`, flushes it, fsyncs it and renames it over the destination. If it
// is destroyed without `Commit()` (an error was thrown, the process was
// killed) the destination is untouched and the temporary file is removed
// (or, after a kill, left as a hidden ".name.tmp.*" file, never as the
// destination itself).
#ifndef NULLSPACE_BASE_ATOMIC_FILE_H_
#define NULLSPACE_BASE_ATOMIC_FILE_H_

#include <fstream>
#include <string>

namespace nullspace {

class AtomicFile {
 public:
  // Throws InputError naming `path` when the temporary file cannot be made.
  explicit AtomicFile(const std::string& path);
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  std::ostream& stream() { return stream_; }
  // Flush, fsync, rename. Throws InputError on any failure.
  void Commit();

  const std::string& path() const { return path_; }

 private:
  std::string path_;
  std::string temporary_path_;
  std::ofstream stream_;
  bool committed_ = false;
};

// Writes `contents` to `path` atomically.
void WriteFileAtomically(const std::string& path, const std::string& contents);

// Reads a whole file; throws InputError naming `path` if it cannot be read.
// Refuses files larger than `max_bytes`.
std::string ReadWholeFile(const std::string& path,
                          size_t max_bytes = size_t{1} << 32);

// ReadWholeFile for text formats (JSON, YAML): also refuses, as soon as it is
// read, a NUL byte, so binary input (/dev/zero, an image) fails at once.
std::string ReadWholeTextFile(const std::string& path,
                              size_t max_bytes = size_t{1} << 32);

}  // namespace nullspace

#endif  // NULLSPACE_BASE_ATOMIC_FILE_H_
