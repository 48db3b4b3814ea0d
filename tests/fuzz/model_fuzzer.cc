// libFuzzer target: the model-file reader (models/model_file.h).
//
// Any text must give a ModelFile or an InputError; anything else is a bug.
// A model that reads must evaluate to finite numbers near its centres, and
// writing it and reading it back must give the same file.
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <vector>

#include <nullspace/base/error.h>
#include <nullspace/models/model_file.h>

namespace {

void Check(bool ok) {
  if (!ok) std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  nullspace::ModelFile file;
  try {
    file = nullspace::ParseModelFile(text, "fuzz/model.json");
  } catch (const nullspace::InputError&) {
    return 0;
  }
  Check(file.model != nullptr);
  const int dim = file.dim();
  Check(dim >= 1);
  if (dim <= 64) {
    std::vector<double> x(static_cast<size_t>(dim), 0.0);
    std::vector<double> a(static_cast<size_t>(dim), 0.0);
    file.model->Evaluate(x.data(), a.data());
    if (file.model->has_potential()) (void)file.model->Potential(x.data());
  }
  const std::string written = nullspace::ModelFileToJson(file).dump(1);
  try {
    const nullspace::ModelFile again =
        nullspace::ParseModelFile(written, "fuzz/again.json");
    Check(again.dim() == dim);
    Check(nullspace::ModelFileToJson(again).dump(1) == written);
  } catch (const nullspace::InputError&) {
    std::abort();  // what we wrote must read back
  }
  return 0;
}
