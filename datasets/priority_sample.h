// A uniform sample of at most `capacity` rows of a data set read in pieces
// (on one process or on many), that does not depend on how the data are cut
// into shards, chunks or processes: every row gets a pseudo-random key from
// its own values (a hash with the seed), and the sample is the `capacity`
// rows with the smallest keys (priority sampling, "bottom-k"). The union of
// the processes' samples, cut to `capacity` again, is the sample of all
// rows; kept rows come back in data order (shard, line).
//
//   PrioritySample sample(50000, columns, seed);
//   for each row: sample.Offer(row, shard, line);
//   sample.Merge(other_process_sample.Serialize());   // on rank 0
//   sample.InDataOrder(&values, &lines);
#ifndef NULLSPACE_DATASETS_PRIORITY_SAMPLE_H_
#define NULLSPACE_DATASETS_PRIORITY_SAMPLE_H_

#include <cstdint>
#include <string>
#include <vector>

#include <nullspace/base/matrix.h>

namespace nullspace::internal {

// The seeded pseudo-random key of `count` values (a row's key here; a
// trajectory id's in datasets/trajectory_sample.h).
uint64_t SampleKey(const double* values, int count, uint64_t seed);

class PrioritySample {
 public:
  PrioritySample(int64_t capacity, int columns, uint64_t seed);

  // Offers one row of `columns` values from line `line` of shard `shard`.
  void Offer(const double* row, int shard, int64_t line);
  int64_t size() const { return static_cast<int64_t>(entries_.size()); }

  // The kept rows as bytes (to send to another process), and the other way.
  std::string Serialize() const;
  void Merge(const std::string& bytes);

  // The kept rows sorted by (shard, line), and their lines.
  void InDataOrder(RowMatrix* values, std::vector<int64_t>* lines) const;

 private:
  struct Entry {
    uint64_t key;
    int64_t shard;
    int64_t line;
    int64_t slot;  // row of rows_
  };
  static bool Before(const Entry& a, const Entry& b);
  void Insert(uint64_t key, int64_t shard, int64_t line, const double* row);

  int64_t capacity_;
  int columns_;
  uint64_t seed_;
  std::vector<Entry> entries_;  // a max-heap by Before: the largest key first
  RowMatrix rows_;
};

}  // namespace nullspace::internal

#endif  // NULLSPACE_DATASETS_PRIORITY_SAMPLE_H_
