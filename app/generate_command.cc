// nullspace generate: placeholder until the simulators land (datasets/).
#include "app/commands.h"
#include "base/error.h"

namespace nullspace {

const char kGenerateUsage[] =
    "usage: nullspace generate PRESET --output DATA.csv\n";

int RunGenerate(const std::vector<std::string>&) {
  throw InputError("generate is not available yet");
}

}  // namespace nullspace
