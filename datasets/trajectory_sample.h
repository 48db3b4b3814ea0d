// A sample of whole trajectories, about `budget` rows, of a data set read in
// pieces (on one process or on many), that does not depend on how the data
// are cut into shards, chunks or processes: the trajectory analogue of
// datasets/priority_sample.h for `method: integrate`, whose rows are
// differences along trajectories.
//
// Every trajectory gets a key, a seeded hash of its id (ids are unique in
// the data: a trajectory lies in one shard, datasets/io/shards.h). The sample
// is the shortest run of trajectories in key order whose rows exceed
// `budget`, without its last trajectory (the smallest key is always kept).
// Each piece keeps its own run with that last trajectory: the union of the
// pieces' runs holds the run of all, so Merge gives the sample of all.
//
//   TrajectorySample sample(50000, columns, seed);
//   for each row: sample.Offer(row, traj, shard, line);  // rows in order
//   sample.Merge(other_process_sample.Serialize());     // on rank 0
//   sample.InDataOrder(&values, &lines);
#ifndef NULLSPACE_DATASETS_TRAJECTORY_SAMPLE_H_
#define NULLSPACE_DATASETS_TRAJECTORY_SAMPLE_H_

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include <nullspace/base/matrix.h>

namespace nullspace::internal {

class TrajectorySample {
 public:
  TrajectorySample(int64_t budget, int columns, uint64_t seed);

  // Offers one row of `columns` values of trajectory `traj` from line `line`
  // of shard `shard`. A trajectory's rows come one after the other.
  void Offer(const double* row, int64_t traj, int shard, int64_t line);

  // The kept trajectories as bytes (to send to another process), and the
  // other way.
  std::string Serialize();
  void Merge(const std::string& bytes);

  // The sample's rows sorted by (shard, line), and their lines.
  void InDataOrder(RowMatrix* values, std::vector<int64_t>* lines);

 private:
  struct Trajectory {
    int64_t traj = 0;
    int64_t shard = 0;
    std::vector<int64_t> lines;
    std::vector<double> values;  // lines.size() × columns, row-major
  };
  // Ordered by (key, shard, first line): equal keys only for equal ids.
  struct Order {
    uint64_t key;
    int64_t shard;
    int64_t line;
    bool operator<(const Order& o) const {
      if (key != o.key) return key < o.key;
      if (shard != o.shard) return shard < o.shard;
      return line < o.line;
    }
  };
  void Close();
  void Keep(Trajectory trajectory);

  int64_t budget_;
  int columns_;
  uint64_t seed_;
  std::map<Order, Trajectory> kept_;
  int64_t kept_rows_ = 0;
  Trajectory open_;  // the trajectory being read
};

}  // namespace nullspace::internal

#endif  // NULLSPACE_DATASETS_TRAJECTORY_SAMPLE_H_
