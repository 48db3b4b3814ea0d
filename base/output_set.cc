#include "base/output_set.h"

#include <sys/stat.h>

#include <algorithm>
#include <filesystem>
#include <system_error>

#include "base/output_checks.h"
#include <nullspace/base/error.h>

namespace nullspace::internal {
namespace {

// The folder part of `path` ("." when there is none) and the name.
std::pair<std::string, std::string> SplitPath(const std::string& path) {
  const size_t slash = path.rfind('/');
  if (slash == std::string::npos) return {".", path};
  return {slash == 0 ? "/" : path.substr(0, slash), path.substr(slash + 1)};
}

}  // namespace

AtomicFile& OutputSet::Add(const std::string& path) {
  Entry entry;
  CheckPathText(path);
  if (IsStandardStream(path)) {
    for (const Entry& other : entries_) {
      if (other.file->is_standard_output()) {
        ThrowInputError(path,
                        "only one output can go to standard output ('-')");
      }
    }
  } else {
    const auto [folder, name] = SplitPath(path);
    struct stat info;
    if (stat(folder.c_str(), &info) == 0) {
      entry.folder_device = info.st_dev;
      entry.folder_inode = info.st_ino;
      entry.name = name;
      for (const Entry& other : entries_) {
        if (!other.name.empty() && other.name == name &&
            other.folder_device == info.st_dev &&
            other.folder_inode == info.st_ino) {
          ThrowInputError(path, "is named as two outputs (also as " +
                                    other.file->path() + ")");
        }
      }
    }
  }
  entry.file = std::make_unique<AtomicFile>(path, inputs_);
  entries_.push_back(std::move(entry));
  return *entries_.back().file;
}

void OutputSet::Remove(const AtomicFile& file) {
  entries_.erase(
      std::remove_if(entries_.begin(), entries_.end(),
                     [&](const Entry& e) { return e.file.get() == &file; }),
      entries_.end());
}

void OutputSet::Commit() {
  for (Entry& entry : entries_) entry.file->Finish();
  for (Entry& entry : entries_) entry.file->Publish();
}

OutputFolder::OutputFolder(const std::string& path) : path_(path) {
  CheckPathText(path);
  std::error_code error;
  created_ = std::filesystem::create_directories(path, error);
  if (error || !std::filesystem::is_directory(path)) {
    ThrowInputError(path, "cannot create the output folder");
  }
}

OutputFolder::~OutputFolder() {
  std::error_code error;
  if (created_ && !kept_) std::filesystem::remove(path_, error);
}

}  // namespace nullspace::internal
