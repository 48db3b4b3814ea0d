// Reads a GenerateSpec from a YAML file (the keys are documented in
// docs/datasets.md). Unknown keys, wrong types and invalid values are
// InputErrors naming "file:line".
//
//   std::string output;
//   GenerateSpec spec = ReadGenerateSpecFile("arm7.yaml", &output);
#ifndef NULLSPACE_DATASETS_IO_GENERATE_SPEC_FILE_H_
#define NULLSPACE_DATASETS_IO_GENERATE_SPEC_FILE_H_

#include <string>

#include <nullspace/datasets/simulation/generate_spec.h>

namespace nullspace {

// `output` receives the file's `output` key (relative to the YAML file's
// folder), or "" when absent.
GenerateSpec ReadGenerateSpecFile(const std::string& path, std::string* output);

}  // namespace nullspace

#endif  // NULLSPACE_DATASETS_IO_GENERATE_SPEC_FILE_H_
