#include "datasets/generate_spec_file.h"

#include "base/error.h"

namespace nullspace {

GenerateSpec ReadGenerateSpecFile(const std::string& path, std::string*) {
  ThrowInputError(path, "YAML specs are not implemented yet");
}

}  // namespace nullspace
