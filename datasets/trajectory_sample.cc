#include "datasets/trajectory_sample.h"

#include <algorithm>
#include <cstring>
#include <iterator>
#include <utility>

#include "datasets/priority_sample.h"
#include <nullspace/base/error.h>

namespace nullspace::internal {

TrajectorySample::TrajectorySample(int64_t budget, int columns, uint64_t seed)
    : budget_(budget), columns_(columns), seed_(seed) {}

void TrajectorySample::Offer(const double* row, int64_t traj, int shard,
                             int64_t line) {
  if (!open_.lines.empty() && (traj != open_.traj || shard != open_.shard))
    Close();
  open_.traj = traj;
  open_.shard = shard;
  open_.lines.push_back(line);
  open_.values.insert(open_.values.end(), row, row + columns_);
}

void TrajectorySample::Close() {
  if (open_.lines.empty()) return;
  Keep(std::move(open_));
  open_ = Trajectory();
}

void TrajectorySample::Keep(Trajectory trajectory) {
  const double id = static_cast<double>(trajectory.traj);
  const Order order{SampleKey(&id, 1, seed_), trajectory.shard,
                    trajectory.lines.front()};
  // Beyond a run that already exceeds the budget: never in the sample.
  if (kept_rows_ > budget_ && kept_.rbegin()->first < order) return;
  kept_rows_ += static_cast<int64_t>(trajectory.lines.size());
  kept_.emplace(order, std::move(trajectory));
  // The run: drop the largest keys while the rows without the last one
  // still exceed the budget.
  while (kept_.size() > 1) {
    const auto last = std::prev(kept_.end());
    const int64_t rest =
        kept_rows_ - static_cast<int64_t>(last->second.lines.size());
    if (rest <= budget_) break;
    kept_rows_ = rest;
    kept_.erase(last);
  }
}

std::string TrajectorySample::Serialize() {
  Close();
  std::string bytes;
  for (const auto& [order, t] : kept_) {
    const int64_t head[3] = {t.traj, t.shard,
                             static_cast<int64_t>(t.lines.size())};
    bytes.append(reinterpret_cast<const char*>(head), sizeof(head));
    bytes.append(reinterpret_cast<const char*>(t.lines.data()),
                 t.lines.size() * sizeof(int64_t));
    bytes.append(reinterpret_cast<const char*>(t.values.data()),
                 t.values.size() * sizeof(double));
  }
  return bytes;
}

void TrajectorySample::Merge(const std::string& bytes) {
  Close();
  size_t at = 0;
  while (at < bytes.size()) {
    int64_t head[3];
    if (bytes.size() - at < sizeof(head))
      throw InputError("a process sent a broken trajectory sample");
    std::memcpy(head, bytes.data() + at, sizeof(head));
    at += sizeof(head);
    const size_t rows = static_cast<size_t>(head[2]);
    const size_t need = rows * (sizeof(int64_t) +
                                sizeof(double) * static_cast<size_t>(columns_));
    if (head[2] <= 0 || bytes.size() - at < need)
      throw InputError("a process sent a broken trajectory sample");
    Trajectory t;
    t.traj = head[0];
    t.shard = head[1];
    t.lines.resize(rows);
    std::memcpy(t.lines.data(), bytes.data() + at, rows * sizeof(int64_t));
    at += rows * sizeof(int64_t);
    t.values.resize(rows * static_cast<size_t>(columns_));
    std::memcpy(t.values.data(), bytes.data() + at,
                t.values.size() * sizeof(double));
    at += t.values.size() * sizeof(double);
    Keep(std::move(t));
  }
}

void TrajectorySample::InDataOrder(RowMatrix* values,
                                   std::vector<int64_t>* lines) {
  Close();
  std::vector<const Trajectory*> sample;
  int64_t rows = 0;
  for (const auto& [order, t] : kept_) {
    // The run without its last trajectory (unless that is the only one).
    if (!sample.empty() &&
        rows + static_cast<int64_t>(t.lines.size()) > budget_)
      break;
    sample.push_back(&t);
    rows += static_cast<int64_t>(t.lines.size());
  }
  std::sort(sample.begin(), sample.end(),
            [](const Trajectory* a, const Trajectory* b) {
              return a->shard != b->shard ? a->shard < b->shard
                                          : a->lines.front() < b->lines.front();
            });
  values->resize(rows, columns_);
  lines->clear();
  int64_t r = 0;
  for (const Trajectory* t : sample) {
    const int64_t n = static_cast<int64_t>(t->lines.size());
    values->middleRows(r, n) =
        Eigen::Map<const RowMatrix>(t->values.data(), n, columns_);
    lines->insert(lines->end(), t->lines.begin(), t->lines.end());
    r += n;
  }
}

}  // namespace nullspace::internal
