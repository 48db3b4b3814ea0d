#include "datasets/io/shards.h"

#include <glob.h>
#include <sys/stat.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <set>
#include <utility>

#include <nullspace/base/error.h>
#include <nullspace/datasets/io/hdf5_reader.h>
#include <nullspace/datasets/io/recording.h>

namespace nullspace {
namespace {

bool HasWildcard(const std::string& path) {
  return path.find_first_of("*?[") != std::string::npos;
}

// Rows of all `parts` (same columns) one after the other.
Dataset Concatenate(std::vector<Dataset> parts) {
  if (parts.size() == 1) return std::move(parts.front());
  int64_t total = 0;
  for (const Dataset& part : parts) total += part.size();
  const Dataset& first = parts.front();
  Dataset out;
  out.path = first.path;
  out.dim = first.dim;
  out.x.resize(total, first.x.cols());
  if (first.has_u()) out.u.resize(total, first.u.cols());
  if (first.has_projection())
    out.projection.resize(total, first.projection.cols());
  if (first.has_t()) out.t.resize(total);
  if (first.has_a()) out.a.resize(total, first.a.cols());
  if (first.has_phi()) out.phi.resize(total);
  int64_t at = 0;
  for (const Dataset& part : parts) {
    const int64_t n = part.size();
    if (n == 0) continue;
    out.x.middleRows(at, n) = part.x;
    if (out.has_u()) out.u.middleRows(at, n) = part.u;
    if (out.has_projection())
      out.projection.middleRows(at, n) = part.projection;
    if (out.has_t()) out.t.segment(at, n) = part.t;
    if (out.has_a()) out.a.middleRows(at, n) = part.a;
    if (out.has_phi()) out.phi.segment(at, n) = part.phi;
    out.traj.insert(out.traj.end(), part.traj.begin(), part.traj.end());
    out.constraint.insert(out.constraint.end(), part.constraint.begin(),
                          part.constraint.end());
    for (int64_t i = 0; i < n; ++i) out.lines.push_back(part.LineOf(i));
    at += n;
  }
  return out;
}

}  // namespace

std::vector<std::string> ExpandShardPatterns(
    const std::string& problem_path, const std::vector<std::string>& entries) {
  std::vector<std::string> paths;
  for (const std::string& entry : entries) {
    if (!HasWildcard(entry)) {
      paths.push_back(entry);
      continue;
    }
    glob_t found{};
    const int status = glob(entry.c_str(), 0, nullptr, &found);
    std::vector<std::string> matched;
    if (status == 0) {
      for (size_t i = 0; i < found.gl_pathc; ++i)
        matched.emplace_back(found.gl_pathv[i]);
    }
    globfree(&found);
    if (matched.empty()) {
      ThrowInputError(problem_path, "data: '" + entry + "' matches no file");
    }
    std::sort(matched.begin(), matched.end());
    paths.insert(paths.end(), matched.begin(), matched.end());
  }
  return paths;
}

ShardReader::ShardReader(std::vector<std::string> paths, ColumnMapping mapping,
                         std::vector<std::string> columns,
                         std::string first_path)
    : paths_(std::move(paths)),
      mapping_(std::move(mapping)),
      columns_(std::move(columns)),
      first_path_(std::move(first_path)) {
  if (paths_.empty()) throw InputError("no data files");
  Open(0);
}

ShardReader::~ShardReader() = default;

void ShardReader::set_threads(int threads) {
  threads_ = threads;
  reader_->set_threads(threads);
}

int64_t ShardReader::header_line() const { return reader_->header_line(); }

void ShardReader::Open(int shard) {
  shard_ = shard;
  reader_ = std::make_unique<CsvReader>(paths_[shard]);
  reader_->set_threads(threads_);
  std::vector<std::string> names;  // renamed by the mapping
  MapCsvReader(reader_.get(), mapping_, &names);
  if (columns_.empty()) {
    columns_ = names;
    first_path_ = paths_[shard];
  }
  if (from_.empty()) {
    from_.resize(columns_.size());
    const auto traj = std::find(columns_.begin(), columns_.end(), "traj");
    traj_column_ =
        traj == columns_.end() ? -1 : static_cast<int>(traj - columns_.begin());
  }
  // Same names as the first shard, in any order.
  const std::set<std::string> first(columns_.begin(), columns_.end());
  const std::set<std::string> here(names.begin(), names.end());
  for (const std::string& name : columns_) {
    if (here.count(name) == 0) {
      ThrowInputError(paths_[shard], reader_->header_line(), 0,
                      "no column '" + name + "', which the first shard (" +
                          first_path_ +
                          ") has: shards must have the same "
                          "columns");
    }
  }
  for (const std::string& name : names) {
    if (first.count(name) == 0) {
      ThrowInputError(paths_[shard], reader_->header_line(), 0,
                      "column '" + name + "' is not in the first shard (" +
                          first_path_ + "): shards must have the same columns");
    }
  }
  permuted_ = false;
  for (size_t i = 0; i < columns_.size(); ++i) {
    from_[i] = static_cast<int>(
        std::find(names.begin(), names.end(), columns_[i]) - names.begin());
    permuted_ = permuted_ || from_[i] != static_cast<int>(i);
  }
}

void ShardReader::CheckTrajectories(const RowMatrix& values,
                                    const std::vector<int64_t>& lines) {
  if (traj_column_ < 0) return;
  for (int64_t r = 0; r < values.rows(); ++r) {
    const double id = values(r, traj_column_);
    // Non-integer ids are reported by DatasetFromCsv.
    if (!(std::abs(id) < 9e15) || id != std::floor(id)) continue;
    const auto [at, inserted] =
        traj_shard_.emplace(static_cast<int64_t>(id), shard_);
    if (!inserted && at->second != shard_) {
      ThrowInputError(paths_[shard_], lines[static_cast<size_t>(r)], 0,
                      "trajectory " + std::to_string(static_cast<int64_t>(id)) +
                          " is also in shard " + paths_[at->second] +
                          ": a trajectory must lie in one shard");
    }
  }
}

int64_t ShardReader::Read(int64_t max_rows, RowMatrix* values,
                          std::vector<int64_t>* lines) {
  while (true) {
    const int64_t got =
        reader_->Read(max_rows, permuted_ ? &raw_ : values, lines);
    if (got > 0) {
      if (permuted_) {
        values->resize(got, static_cast<int64_t>(columns_.size()));
        for (size_t i = 0; i < columns_.size(); ++i)
          values->col(static_cast<int64_t>(i)) = raw_.col(from_[i]);
      }
      CheckTrajectories(*values, *lines);
      return got;
    }
    if (shard_ + 1 >= num_shards()) {
      values->resize(0, static_cast<int64_t>(columns_.size()));
      lines->clear();
      return 0;
    }
    Open(shard_ + 1);
  }
}

std::pair<int, int> ShardsOfProcess(const std::vector<std::string>& paths,
                                    int rank, int size) {
  std::vector<double> bytes(paths.size(), 1.0);
  for (size_t k = 0; k < paths.size(); ++k) {
    struct stat info;
    if (stat(paths[k].c_str(), &info) == 0)
      bytes[k] = std::max(1.0, static_cast<double>(info.st_size));
  }
  const double total = std::accumulate(bytes.begin(), bytes.end(), 0.0);
  // Shard k goes to the process whose share of the bytes holds its middle.
  int begin = static_cast<int>(paths.size()), end = 0;
  double before = 0.0;
  for (size_t k = 0; k < paths.size(); ++k) {
    const int owner = std::min(
        size - 1, static_cast<int>(size * (before + bytes[k] / 2) / total));
    before += bytes[k];
    if (owner == rank) {
      begin = std::min(begin, static_cast<int>(k));
      end = static_cast<int>(k) + 1;
    }
  }
  if (end == 0) begin = end = 0;
  return {begin, end};
}

Dataset ReadShards(const std::vector<std::string>& paths,
                   const DatasetRequirements& required,
                   const ColumnMapping& mapping) {
  if (paths.empty()) throw InputError("no data files");
  std::vector<Dataset> parts;
  std::unordered_map<int64_t, size_t> traj_shard;  // id → shard it is in
  std::vector<std::string> first_columns;  // the first CSV shard's header
  for (size_t k = 0; k < paths.size(); ++k) {
    if (paths.size() > 1 && !IsHdf5File(paths[k])) {
      // The header against the first shard's, naming the column that
      // differs (ShardReader's check).
      const ShardReader header({paths[k]}, mapping, first_columns,
                               paths.front());
      if (first_columns.empty()) first_columns = header.columns();
    }
    parts.push_back(ReadRecording(paths[k], required, mapping));
    const Dataset& part = parts.back();
    const Dataset& first = parts.front();
    const bool same =
        part.dim == first.dim && part.has_u() == first.has_u() &&
        part.has_projection() == first.has_projection() &&
        part.has_traj() == first.has_traj() && part.has_t() == first.has_t() &&
        part.has_a() == first.has_a() && part.has_phi() == first.has_phi() &&
        part.has_constraint() == first.has_constraint();
    if (!same) {
      ThrowInputError(paths[k], "its columns differ from the first shard's (" +
                                    paths[0] +
                                    "): shards must have the same columns");
    }
    for (int64_t n = 0; n < part.size(); ++n) {
      const int64_t id = part.has_traj() ? part.traj[n] : -1;
      if (!part.has_traj()) break;
      const auto [at, inserted] = traj_shard.emplace(id, k);
      if (!inserted && at->second != k) {
        ThrowInputError(paths[k], part.LineOf(n), 0,
                        "trajectory " + std::to_string(id) +
                            " is also in shard " + paths[at->second] +
                            ": a trajectory must lie in one shard");
      }
    }
  }
  return Concatenate(std::move(parts));
}

}  // namespace nullspace
