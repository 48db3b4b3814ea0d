// The files `simulate` writes into its --output folder: <task>.csv for each
// task and grid.csv when a grid is asked for. The folder is made and every
// file checked (its temporary file made) before the work, so that a bad path
// fails at once; Commit() replaces them all together (base/output_set.h).
#ifndef NULLSPACE_APP_SIMULATE_OUTPUTS_H_
#define NULLSPACE_APP_SIMULATE_OUTPUTS_H_

#include <string>
#include <vector>

#include "base/output_set.h"
#include <nullspace/base/atomic_file.h>

namespace nullspace {

class SimulateOutputs {
 public:
  // `inputs`: the files the command reads (none may be overwritten).
  SimulateOutputs(const std::string& folder,
                  const std::vector<std::string>& tasks, bool grid,
                  std::vector<std::string> inputs)
      : folder_(folder), outputs_(std::move(inputs)) {
    for (const std::string& task : tasks) {
      task_files_.push_back(&outputs_.Add(folder + "/" + task + ".csv"));
    }
    if (grid) grid_file_ = &outputs_.Add(folder + "/grid.csv");
  }

  AtomicFile* task_file(size_t i) const { return task_files_[i]; }
  AtomicFile* grid_file() const { return grid_file_; }  // null without a grid

  void Commit() {
    outputs_.Commit();
    folder_.Keep();
  }

 private:
  // Declared first: made before the files, removed (when still empty) after
  // their temporary files are.
  internal::OutputFolder folder_;
  internal::OutputSet outputs_;
  std::vector<AtomicFile*> task_files_;
  AtomicFile* grid_file_ = nullptr;
};

}  // namespace nullspace

#endif  // NULLSPACE_APP_SIMULATE_OUTPUTS_H_
