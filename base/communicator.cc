#include "base/communicator.h"

#include <exception>
#include <new>

namespace nullspace::internal {
namespace {

Communicator* world = nullptr;

}  // namespace

void Communicator::Agree(const std::function<void()>& step) {
  if (size() == 1) {
    step();
    return;
  }
  bool failed = false;
  std::string message;
  try {
    step();
  } catch (const std::bad_alloc&) {
    failed = true;
    message = "out of memory (process " + std::to_string(rank()) + ")";
  } catch (const std::exception& e) {
    failed = true;
    message = e.what();
  }
  if (AnyFailed(failed, &message)) throw SharedError(message);
}

void Communicator::AllSum(std::vector<double>* values) {
  SumToRoot(values->data(), static_cast<int64_t>(values->size()));
  Broadcast(values);
}

void Communicator::AllMax(std::vector<double>* values) {
  // The vectors are small: gathered to rank 0, compared there.
  std::string mine(reinterpret_cast<const char*>(values->data()),
                   values->size() * sizeof(double));
  const std::vector<std::string> all = GatherToRoot(mine);
  if (rank() == 0) {
    for (const std::string& other : all) {
      const double* v = reinterpret_cast<const double*>(other.data());
      for (size_t i = 0; i < values->size(); ++i)
        if (v[i] > (*values)[i]) (*values)[i] = v[i];
    }
  }
  Broadcast(values);
}

Communicator& World() {
  static Communicator one;
  return world != nullptr ? *world : one;
}

void SetWorld(Communicator* installed) { world = installed; }

}  // namespace nullspace::internal
