// Helpers for the reliability tests: the failure rule of docs/interface.md
// (exit status 1, exactly one stderr line "error: …" naming the file, never a
// signal) and small model and data files.
#ifndef NULLSPACE_TESTS_RELIABILITY_RELIABILITY_UTIL_H_
#define NULLSPACE_TESTS_RELIABILITY_RELIABILITY_UTIL_H_

#include <dirent.h>
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "tests/test_util.h"
#include <nullspace/models/model_file.h>
#include <nullspace/models/rbf_potential.h>

namespace nullspace::test {

// The failure rule: status 1, no signal, one line on stderr that starts with
// "error: " and contains `names` (the file, usually).
inline ::testing::AssertionResult FailsCleanly(const AppResult& result,
                                               const std::string& names) {
  if (result.signal != 0) {
    return ::testing::AssertionFailure() << "killed by signal " << result.signal
                                         << "; stderr: " << result.err;
  }
  if (result.status != 1) {
    return ::testing::AssertionFailure() << "exit status " << result.status
                                         << " (want 1); stderr: " << result.err;
  }
  const size_t newline = result.err.find('\n');
  if (result.err.rfind("error: ", 0) != 0 || newline == std::string::npos ||
      newline + 1 != result.err.size()) {
    return ::testing::AssertionFailure()
           << "stderr is not one 'error:' line: '" << result.err << "'";
  }
  if (result.err.find(names) == std::string::npos) {
    return ::testing::AssertionFailure()
           << "the error does not name '" << names << "': " << result.err;
  }
  return ::testing::AssertionSuccess() << result.err;
}

// A fresh sub-folder of TempDir().
// The names in a folder (without . and ..), sorted: ListDir.
// WriteSmallModel writes a 2-centre RBF potential model of dimension `dim`
// and returns its path; `weight` scales the weights (1e308 makes predictions
// overflow).
inline std::string FreshDir(const std::string& name) {
  std::filesystem::remove_all(TempDir() + "/" + name);
  return TempSubdir(name);
}

inline std::vector<std::string> ListDir(const std::string& dir) {
  std::vector<std::string> names;
  if (DIR* d = opendir(dir.c_str())) {
    while (const dirent* entry = readdir(d)) {
      const std::string name = entry->d_name;
      if (name != "." && name != "..") names.push_back(name);
    }
    closedir(d);
  }
  std::sort(names.begin(), names.end());
  return names;
}

inline std::string WriteSmallModel(const std::string& path, int dim,
                                   double weight = 1.0) {
  RowMatrix centres = RowMatrix::Zero(2, dim);
  centres(1, 0) = 1.0;
  VectorXd weights(2);
  weights << weight, -0.5 * weight;
  ModelFile file;
  file.method = nullspace::Method::kPotential;
  file.projection = nullspace::ProjectionMode::kKnown;
  file.model =
      std::make_shared<RbfPotential>(GaussianRbf(centres, 0.5), weights);
  WriteModelFile(path, file);
  return path;
}

}  // namespace nullspace::test

#endif  // NULLSPACE_TESTS_RELIABILITY_RELIABILITY_UTIL_H_
