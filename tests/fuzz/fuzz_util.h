// Shared by the libFuzzer targets: an in-memory file that readers taking a
// path can open (a memfd seen through /proc/self/fd), so fuzzing does not
// touch the disk.
#ifndef NULLSPACE_TESTS_FUZZ_FUZZ_UTIL_H_
#define NULLSPACE_TESTS_FUZZ_FUZZ_UTIL_H_

#include <sys/mman.h>
#include <unistd.h>

#include <cstdint>
#include <cstdlib>
#include <string>

namespace nullspace::fuzzing {

class MemoryFile {
 public:
  MemoryFile() {
    fd_ = memfd_create("nullspace_fuzz", 0);
    if (fd_ < 0) std::abort();
    path_ = "/proc/self/fd/" + std::to_string(fd_);
  }
  // Replaces the contents; returns the path to open.
  const std::string& Set(const uint8_t* data, size_t size) {
    if (ftruncate(fd_, 0) != 0) std::abort();
    size_t done = 0;
    while (done < size) {
      const ssize_t n =
          pwrite(fd_, data + done, size - done, static_cast<off_t>(done));
      if (n <= 0) std::abort();
      done += static_cast<size_t>(n);
    }
    return path_;
  }

 private:
  int fd_ = -1;
  std::string path_;
};

}  // namespace nullspace::fuzzing

#endif  // NULLSPACE_TESTS_FUZZ_FUZZ_UTIL_H_
