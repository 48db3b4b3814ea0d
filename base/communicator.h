// The processes one solve runs on: one process (the default), or P
// processes under `mpirun` (app/mpi_communicator.cc installs them with
// SetWorld; docs/scaling.md).
//
// Every process makes the same collective calls in the same order. A step
// that can fail on some processes only (a bad shard, out of memory) runs
// inside Agree: then every process fails together with the message of the
// lowest failing rank, instead of the others waiting for it forever.
//
//   World().Agree([&] { local = ReadMyShards(); });
//   World().SumToRoot(sums.data(), sums.size());  // rank 0 has the total
#ifndef NULLSPACE_BASE_COMMUNICATOR_H_
#define NULLSPACE_BASE_COMMUNICATOR_H_

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include <nullspace/base/error.h>

namespace nullspace::internal {

// An InputError every process raised together (Agree); rank 0 prints it,
// the others end with status 1 silently.
class SharedError : public InputError {
 public:
  explicit SharedError(const std::string& message) : InputError(message) {}
};

class Communicator {
 public:
  virtual ~Communicator() = default;
  virtual int rank() const { return 0; }
  virtual int size() const { return 1; }

  // Runs `step` on every process. On one process its exceptions pass
  // through unchanged; on several, a failure anywhere (InputError, out of
  // memory, any std::exception) makes every process throw one SharedError
  // with the lowest failing rank's message.
  void Agree(const std::function<void()>& step);

  // Rank 0 gets the element-wise sum over the processes' `values` (the
  // others' are left unspecified), added in a fixed order (a binary tree
  // over the ranks), so the result does not depend on timing.
  virtual void SumToRoot(double* values, int64_t count) {
    (void)values;
    (void)count;
  }
  // As SumToRoot for `count` double-double numbers packed as [hi…, lo…]
  // (base/compensated_sum.h, 2 × count doubles): the sum does not depend
  // on P either, to the last bit of the rounded total.
  virtual void CompensatedSumToRoot(double* packed, int64_t count) {
    (void)packed;
    (void)count;
  }
  // Every process gets rank 0's value (resized as needed).
  virtual void Broadcast(std::vector<double>* values) { (void)values; }
  virtual void Broadcast(std::string* bytes) { (void)bytes; }
  // Rank 0 gets every process' `mine`, by rank; the others get nothing.
  virtual std::vector<std::string> GatherToRoot(const std::string& mine) {
    return {mine};
  }

  // SumToRoot then Broadcast: every process has the (same) sums.
  void AllSum(std::vector<double>* values);
  // The element-wise maximum on every process.
  void AllMax(std::vector<double>* values);

 protected:
  // True when some process failed; then `*message` is the lowest failing
  // rank's message on every process.
  virtual bool AnyFailed(bool failed, std::string* message) {
    (void)message;
    return failed;
  }
};

// The processes of this program (one, unless SetWorld was called).
Communicator& World();
// Installs `world` (not owned; null: back to one process).
void SetWorld(Communicator* world);

}  // namespace nullspace::internal

#endif  // NULLSPACE_BASE_COMMUNICATOR_H_
