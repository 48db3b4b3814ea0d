#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <random>
#include <sstream>
#include <stdexcept>

#include "base/output_checks.h"
#include "base/signal_cleanup.h"
#include <nullspace/base/atomic_file.h>
#include <nullspace/base/error.h>

namespace nullspace {

using internal::CheckOutputPath;
using internal::CheckPathText;
using internal::IsStandardStream;
using internal::RegisterTemporaryFile;
using internal::UnregisterTemporaryFile;

namespace {

std::string TemporaryPathFor(const std::string& path) {
  const size_t slash = path.rfind('/');
  const std::string dir =
      slash == std::string::npos ? std::string() : path.substr(0, slash + 1);
  const std::string name =
      slash == std::string::npos ? path : path.substr(slash + 1);
  std::random_device device;
  return dir + "." + name + ".tmp." + std::to_string(getpid()) + "." +
         std::to_string(device() % 1000000);
}

}  // namespace

AtomicFile::AtomicFile(const std::string& path,
                       const std::vector<std::string>& inputs)
    : path_(path) {
  struct stat existing;
  const bool exists = CheckOutputPath(path, inputs, &existing);
  if (IsStandardStream(path)) {
    out_ = &std::cout;
    out_->precision(17);
    return;
  }
  temporary_path_ = TemporaryPathFor(path);
  // Registered before it exists, so that no signal can leave it behind.
  cleanup_slot_ = RegisterTemporaryFile(temporary_path_);
  stream_.open(temporary_path_, std::ios::binary | std::ios::trunc);
  if (!stream_) {
    const std::string reason = std::strerror(errno);
    UnregisterTemporaryFile(cleanup_slot_);
    ThrowInputError(path, "cannot create output file: " + reason);
  }
  if (exists) {
    // The replacement keeps the replaced file's mode and, where the system
    // allows it (root), its owner; failures to change the owner are fine.
    if (chown(temporary_path_.c_str(), existing.st_uid, existing.st_gid) != 0) {
      errno = 0;
    }
    chmod(temporary_path_.c_str(), existing.st_mode & 07777);
  }
  stream_.precision(17);
}

AtomicFile::~AtomicFile() {
  if (!committed_ && !is_standard_output()) {
    stream_.close();
    std::remove(temporary_path_.c_str());
    UnregisterTemporaryFile(cleanup_slot_);
  }
}

void AtomicFile::Finish() {
  if (finished_) return;
  if (is_standard_output()) {
    std::cout.flush();
    const bool ok = static_cast<bool>(std::cout) && std::fflush(stdout) == 0 &&
                    !std::ferror(stdout);
    if (!ok) {
      ThrowInputError("standard output",
                      std::string("write failed: ") + std::strerror(errno));
    }
    finished_ = true;
    return;
  }
  stream_.flush();
  const bool ok = static_cast<bool>(stream_);
  stream_.close();
  if (!ok) ThrowInputError(path_, "write failed (disk full?)");
  const int fd = open(temporary_path_.c_str(), O_RDONLY);
  if (fd >= 0) {
    fsync(fd);
    close(fd);
  }
  finished_ = true;
}

void AtomicFile::Publish() {
  if (!finished_) throw std::logic_error("AtomicFile::Publish before Finish");
  if (committed_) return;
  if (!is_standard_output() &&
      std::rename(temporary_path_.c_str(), path_.c_str()) != 0) {
    ThrowInputError(path_, std::string("cannot write output file: ") +
                               std::strerror(errno));
  }
  UnregisterTemporaryFile(cleanup_slot_);
  committed_ = true;
}

void AtomicFile::Commit() {
  Finish();
  Publish();
}

void WriteFileAtomically(const std::string& path, const std::string& contents,
                         const std::vector<std::string>& inputs) {
  AtomicFile file(path, inputs);
  file.stream() << contents;
  file.Commit();
}

namespace {

std::string ReadFileBounded(const std::string& path, size_t max_bytes,
                            bool text) {
  CheckPathText(path);
  const bool standard_input = IsStandardStream(path);
  struct stat info;
  if (standard_input ? fstat(STDIN_FILENO, &info) != 0
                     : stat(path.c_str(), &info) != 0) {
    ThrowInputError(path, std::string("cannot open: ") + std::strerror(errno));
  }
  if (S_ISDIR(info.st_mode))
    ThrowInputError(path, "is a directory, not a file");
  if (S_ISREG(info.st_mode) && static_cast<size_t>(info.st_size) > max_bytes) {
    ThrowInputError(
        path, "file is larger than " + std::to_string(max_bytes) + " bytes");
  }
  std::FILE* file = standard_input ? stdin : std::fopen(path.c_str(), "rb");
  if (file == nullptr) {
    ThrowInputError(path, std::string("cannot open: ") + std::strerror(errno));
  }
  // Read in blocks up to one byte past the limit: files that grow while
  // being read, pipes and devices (/dev/zero) cannot exhaust memory.
  std::string contents;
  if (S_ISREG(info.st_mode)) {
    contents.reserve(static_cast<size_t>(info.st_size) + 1);
  }
  char block[1 << 16];
  while (contents.size() <= max_bytes) {
    const size_t want =
        std::min(sizeof(block), max_bytes + 1 - contents.size());
    const size_t got = std::fread(block, 1, want, file);
    const void* nul = text ? std::memchr(block, '\0', got) : nullptr;
    if (nul != nullptr) {
      if (!standard_input) std::fclose(file);
      const size_t at =
          contents.size() +
          static_cast<size_t>(static_cast<const char*>(nul) - block);
      ThrowInputError(path, "binary data (a NUL byte at offset " +
                                std::to_string(at) + "), not a text file");
    }
    contents.append(block, got);
    if (got < want) break;
  }
  const bool failed = std::ferror(file) != 0;
  const int error = errno;
  if (!standard_input) std::fclose(file);
  if (failed) {
    ThrowInputError(path, std::string("read error: ") + std::strerror(error));
  }
  if (contents.size() > max_bytes) {
    ThrowInputError(
        path, "file is larger than " + std::to_string(max_bytes) + " bytes");
  }
  return contents;
}

}  // namespace

std::string ReadWholeFile(const std::string& path, size_t max_bytes) {
  return ReadFileBounded(path, max_bytes, false);
}

std::string ReadWholeTextFile(const std::string& path, size_t max_bytes) {
  return ReadFileBounded(path, max_bytes, true);
}

}  // namespace nullspace
