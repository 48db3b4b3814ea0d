// The outputs of one command, written all or nothing.
//
//   OutputSet outputs({problem_path, data_path});   // the command's inputs
//   AtomicFile& model = outputs.Add(model_path);    // checked now, before
//   AtomicFile& table = outputs.Add(table_path);    // any work is done
//   ... compute, write model.stream() and table.stream() ...
//   outputs.Commit();
//
// Add checks each path (base/output_checks.h: not a special file, not one
// of the inputs, not named twice) and creates its temporary file, so a
// missing folder or a refused path is reported before the work. Commit first
// finishes every file (flush, fsync: a full disk fails here, and then no
// destination has changed), then renames them all. Files not committed are
// removed with the set. The renames are the only step that can leave some
// destinations replaced and not others, and renaming within a folder
// fails only when the folder itself changes under the program.
#ifndef NULLSPACE_BASE_OUTPUT_SET_H_
#define NULLSPACE_BASE_OUTPUT_SET_H_

#include <sys/types.h>

#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <nullspace/base/atomic_file.h>

namespace nullspace::internal {

class OutputSet {
 public:
  explicit OutputSet(std::vector<std::string> inputs = {})
      : inputs_(std::move(inputs)) {}

  // Checks `path` and creates its temporary file; throws InputError. The
  // reference stays valid for the set's life.
  AtomicFile& Add(const std::string& path);
  // Drops a file that turned out not to be needed: its destination is left
  // as it was.
  void Remove(const AtomicFile& file);
  // Finishes every file, then publishes them all. Throws InputError.
  void Commit();

 private:
  struct Entry {
    std::unique_ptr<AtomicFile> file;
    dev_t folder_device = 0;  // the destination's folder and file name,
    ino_t folder_inode = 0;   // to refuse one file named twice
    std::string name;
  };
  std::vector<std::string> inputs_;
  std::vector<Entry> entries_;
};

// An output folder (simulate --output DIR), created when missing and removed
// again, when it was created here and is still empty, unless Keep() is
// called once its files are committed.
class OutputFolder {
 public:
  explicit OutputFolder(const std::string& path);  // InputError if it cannot
  ~OutputFolder();
  OutputFolder(const OutputFolder&) = delete;
  OutputFolder& operator=(const OutputFolder&) = delete;
  void Keep() { kept_ = true; }

 private:
  std::string path_;
  bool created_ = false;
  bool kept_ = false;
};

}  // namespace nullspace::internal

#endif  // NULLSPACE_BASE_OUTPUT_SET_H_
