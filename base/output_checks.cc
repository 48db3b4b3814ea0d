#include "base/output_checks.h"

#include <unistd.h>

#include <cerrno>
#include <cstring>

#include <nullspace/base/error.h>

namespace nullspace::internal {
namespace {

const char* KindOf(mode_t mode) {
  if (S_ISDIR(mode)) return "a folder";
  if (S_ISLNK(mode)) return "a symbolic link";
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  if (S_ISFIFO(mode)) return "a FIFO (named pipe)";
  if (S_ISSOCK(mode)) return "a socket";
  return "not a regular file";
}

}  // namespace

std::string PrintablePath(const std::string& path) {
  std::string out;
  for (const char c : path) {
    if (c == '\0') {
      out += "\\0";
    } else {
      out += c;
    }
  }
  return out;
}

void CheckPathText(const std::string& path) {
  if (path.empty()) throw InputError("an empty file name");
  if (path.find('\0') != std::string::npos) {
    ThrowInputError(PrintablePath(path),
                    "a file name cannot contain a NUL character (\\0)");
  }
}

bool CheckOutputPath(const std::string& path,
                     const std::vector<std::string>& inputs,
                     struct stat* existing) {
  CheckPathText(path);
  if (IsStandardStream(path)) return false;
  if (lstat(path.c_str(), existing) != 0) {
    if (errno == ENOENT) return false;
    // ENOTDIR, EACCES…: creating the temporary file reports it.
    return false;
  }
  if (S_ISDIR(existing->st_mode)) {
    ThrowInputError(path, "is a directory, cannot write the output there");
  }
  if (!S_ISREG(existing->st_mode)) {
    ThrowInputError(path, std::string("is ") + KindOf(existing->st_mode) +
                              ", not a regular file: refusing to replace it "
                              "(write to a regular file, or '-' for standard "
                              "output)");
  }
  if (existing->st_nlink > 1) {
    ThrowInputError(path, "has " + std::to_string(existing->st_nlink) +
                              " hard links: replacing it would leave the "
                              "other names with the old contents (remove "
                              "them or write elsewhere)");
  }
  for (const std::string& input : inputs) {
    if (input.empty() || input.find('\0') != std::string::npos) continue;
    struct stat info;
    const int status = IsStandardStream(input) ? fstat(STDIN_FILENO, &info)
                                               : stat(input.c_str(), &info);
    if (status != 0) continue;
    if (info.st_dev == existing->st_dev && info.st_ino == existing->st_ino) {
      ThrowInputError(
          path, "is also an input of this command (" +
                    (IsStandardStream(input) ? std::string("standard input")
                                             : input) +
                    "): refusing to overwrite it");
    }
  }
  return true;
}

}  // namespace nullspace::internal
