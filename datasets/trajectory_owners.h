// Which shard each trajectory id is in, over the shards of several
// processes: a trajectory must lie in one shard (datasets/io/shards.h), and a
// ShardReader sees only its own process' shards. Each process records its
// ids (the first line of each), rank 0 merges every process' record and
// reports the first row, in data order, of a trajectory that is also in an
// earlier shard, with the message a single ShardReader gives.
//
//   TrajectoryOwners owners;
//   for each row: owners.Record(traj, shard, line);   // global shard index
//   rank 0: owners.Merge(other.Serialize()); owners.Check(all_paths);
#ifndef NULLSPACE_DATASETS_TRAJECTORY_OWNERS_H_
#define NULLSPACE_DATASETS_TRAJECTORY_OWNERS_H_

#include <cstdint>
#include <string>
#include <unordered_map>
#include <vector>

namespace nullspace::internal {

class TrajectoryOwners {
 public:
  // A row of trajectory `traj` on line `line` of shard `shard`.
  void Record(int64_t traj, int shard, int64_t line);

  // 24 bytes per trajectory and shard.
  std::string Serialize() const;
  void Merge(const std::string& bytes);

  // Throws InputError "SHARD:LINE: trajectory N is also in shard FIRST: a
  // trajectory must lie in one shard" (`paths`: every shard, by index).
  void Check(const std::vector<std::string>& paths) const;

 private:
  struct Owner {
    int64_t traj, shard, line;
  };
  std::vector<Owner> owners_;                 // one per (trajectory, shard)
  std::unordered_map<int64_t, size_t> seen_;  // Record's: traj → owners_ index
  int64_t last_traj_ = 0;
  int last_shard_ = -1;
};

}  // namespace nullspace::internal

#endif  // NULLSPACE_DATASETS_TRAJECTORY_OWNERS_H_
