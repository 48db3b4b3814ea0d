#include "datasets/trajectory_owners.h"

#include <algorithm>
#include <cstring>
#include <tuple>

#include <nullspace/base/error.h>

namespace nullspace::internal {

void TrajectoryOwners::Record(int64_t traj, int shard, int64_t line) {
  if (shard == last_shard_ && traj == last_traj_) return;  // the same run
  last_traj_ = traj;
  last_shard_ = shard;
  const auto [at, inserted] = seen_.emplace(traj, owners_.size());
  // A second shard of this process: its ShardReader reports that.
  if (inserted) owners_.push_back({traj, shard, line});
}

std::string TrajectoryOwners::Serialize() const {
  std::string bytes(owners_.size() * sizeof(Owner), '\0');
  if (!owners_.empty()) std::memcpy(bytes.data(), owners_.data(), bytes.size());
  return bytes;
}

void TrajectoryOwners::Merge(const std::string& bytes) {
  if (bytes.size() % sizeof(Owner) != 0)
    throw InputError("a process sent a broken list of trajectories");
  const size_t n = bytes.size() / sizeof(Owner);
  const size_t at = owners_.size();
  owners_.resize(at + n);
  if (n > 0) std::memcpy(&owners_[at], bytes.data(), bytes.size());
}

void TrajectoryOwners::Check(const std::vector<std::string>& paths) const {
  std::vector<Owner> sorted = owners_;
  std::sort(sorted.begin(), sorted.end(), [](const Owner& a, const Owner& b) {
    return std::tie(a.traj, a.shard, a.line) <
           std::tie(b.traj, b.shard, b.line);
  });
  // The conflict a reader of every shard in order meets first: the smallest
  // (shard, line) of a trajectory's rows after its first shard.
  const Owner* worst = nullptr;
  int64_t first_shard = 0;
  for (size_t i = 1; i < sorted.size(); ++i) {
    const Owner& a = sorted[i - 1];
    const Owner& b = sorted[i];
    if (a.traj != b.traj || a.shard == b.shard) continue;
    size_t first = i - 1;
    while (first > 0 && sorted[first - 1].traj == b.traj) --first;
    if (worst == nullptr ||
        std::tie(b.shard, b.line) < std::tie(worst->shard, worst->line)) {
      worst = &b;
      first_shard = sorted[first].shard;
    }
  }
  if (worst == nullptr) return;
  ThrowInputError(paths.at(static_cast<size_t>(worst->shard)), worst->line, 0,
                  "trajectory " + std::to_string(worst->traj) +
                      " is also in shard " +
                      paths.at(static_cast<size_t>(first_shard)) +
                      ": a trajectory must lie in one shard");
}

}  // namespace nullspace::internal
