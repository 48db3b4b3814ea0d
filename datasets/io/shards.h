// A data set split over several CSV files ("shards", docs/interface.md:
// `data: [part-0.csv, part-1.csv]` or `data: 'shards/part-*.csv'`), read as
// one data set in shard order.
//
// Shards must name the same columns (in any order; rows are given in the
// first shard's column order). Trajectory ids are kept as written, so a
// trajectory must lie in one shard: an id seen in two shards is an error.
// Every error names the shard's file (and line).
//
//   ShardReader reader(paths);
//   while (reader.Read(4096, &values, &lines) > 0) { … reader.path() … }
#ifndef NULLSPACE_DATASETS_IO_SHARDS_H_
#define NULLSPACE_DATASETS_IO_SHARDS_H_

#include <cstdint>
#include <memory>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

#include <nullspace/base/matrix.h>
#include <nullspace/datasets/dataset.h>
#include <nullspace/datasets/io/column_mapping.h>
#include <nullspace/datasets/io/csv.h>

namespace nullspace {

// Expands the entries of a problem file's `data:` (already resolved paths):
// an entry with a wildcard (*, ?, [) is replaced by the files it matches,
// sorted by name; one that matches nothing is an InputError naming
// `problem_path`.
std::vector<std::string> ExpandShardPatterns(
    const std::string& problem_path, const std::vector<std::string>& entries);

// Reads shards one after the other in chunks of rows.
class ShardReader {
 public:
  // Opens the first shard (at least one path); every shard's header is
  // renamed by `mapping` (datasets/io/recording.h). Rows come in the first
  // shard's column order, or in `columns` (the header of `first_path`, an
  // earlier shard another process reads) when given. Throws InputError.
  explicit ShardReader(std::vector<std::string> paths,
                       ColumnMapping mapping = {},
                       std::vector<std::string> columns = {},
                       std::string first_path = {});
  ~ShardReader();

  // Threads that parse a batch (CsvReader::set_threads), for every shard.
  void set_threads(int threads);

  // The first shard's header; every row is returned in this order.
  // (names after the mapping).
  const std::vector<std::string>& columns() const { return columns_; }
  // The shard the last Read came from (its file, header line, index).
  const std::string& path() const { return paths_[shard_]; }
  int64_t header_line() const;
  int shard() const { return shard_; }
  int num_shards() const { return static_cast<int>(paths_.size()); }

  // Reads up to `max_rows` rows of one shard, moving on to the next shard
  // when the current one has ended; returns 0 when every shard is read.
  // Throws InputError (bad rows, columns that differ from the first shard's,
  // a trajectory id already seen in an earlier shard).
  int64_t Read(int64_t max_rows, RowMatrix* values,
               std::vector<int64_t>* lines);

 private:
  void Open(int shard);
  void CheckTrajectories(const RowMatrix& values,
                         const std::vector<int64_t>& lines);

  std::vector<std::string> paths_;
  ColumnMapping mapping_;
  std::vector<std::string> columns_;
  std::string first_path_;  // whose header columns_ is
  int shard_ = 0;
  std::unique_ptr<CsvReader> reader_;
  int threads_ = 0;
  std::vector<int> from_;  // column i of the output is the shard's from_[i]
  bool permuted_ = false;
  RowMatrix raw_;
  int traj_column_ = -1;  // in the output order; -1: no trajectories
  std::unordered_map<int64_t, int> traj_shard_;  // id → shard it is in
};

// The shards process `rank` of `size` reads: a contiguous range
// [first, second) of `paths`, balanced by file size (whole shards, so whole
// trajectories); empty when there are fewer shards than processes.
std::pair<int, int> ShardsOfProcess(const std::vector<std::string>& paths,
                                    int rank, int size);

// Reads every shard as one Dataset: each shard as ReadRecording reads it
// (CSV or HDF5, `mapping` applied, errors naming the shard), then the
// shards in order. Shards must hold the same fields, and a trajectory id
// may not appear in two shards. `path` of the result is the first shard's;
// `lines` are the shards' own lines.
Dataset ReadShards(const std::vector<std::string>& paths,
                   const DatasetRequirements& required = {},
                   const ColumnMapping& mapping = {});

}  // namespace nullspace

#endif  // NULLSPACE_DATASETS_IO_SHARDS_H_
