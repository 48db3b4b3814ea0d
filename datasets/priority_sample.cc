#include "datasets/priority_sample.h"

#include <algorithm>
#include <cstring>
#include <numeric>

#include <nullspace/base/error.h>

namespace nullspace::internal {
namespace {

// SplitMix64's finaliser: a well-mixed 64-bit hash step.
uint64_t Mix(uint64_t z) {
  z += 0x9e3779b97f4a7c15ULL;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

}  // namespace

uint64_t SampleKey(const double* values, int count, uint64_t seed) {
  uint64_t h = Mix(seed);
  for (int c = 0; c < count; ++c) {
    uint64_t bits;
    std::memcpy(&bits, &values[c], sizeof(bits));
    h = Mix(h ^ bits);
  }
  return h;
}

PrioritySample::PrioritySample(int64_t capacity, int columns, uint64_t seed)
    : capacity_(capacity), columns_(columns), seed_(seed) {}

bool PrioritySample::Before(const Entry& a, const Entry& b) {
  // Equal keys (identical rows) are ordered by where they are.
  if (a.key != b.key) return a.key < b.key;
  if (a.shard != b.shard) return a.shard < b.shard;
  return a.line < b.line;
}

void PrioritySample::Insert(uint64_t key, int64_t shard, int64_t line,
                            const double* row) {
  Entry entry{key, shard, line, size()};
  if (size() < capacity_) {
    if (size() >= rows_.rows()) {
      rows_.conservativeResize(
          std::min<int64_t>(capacity_,
                            std::max<int64_t>(2 * rows_.rows(), 1024)),
          columns_);
    }
  } else {
    if (capacity_ == 0 || !Before(entry, entries_.front())) return;
    std::pop_heap(entries_.begin(), entries_.end(), Before);
    entry.slot = entries_.back().slot;
    entries_.pop_back();
  }
  std::memcpy(rows_.row(entry.slot).data(), row, sizeof(double) * columns_);
  entries_.push_back(entry);
  std::push_heap(entries_.begin(), entries_.end(), Before);
}

void PrioritySample::Offer(const double* row, int shard, int64_t line) {
  Insert(SampleKey(row, columns_, seed_), shard, line, row);
}

std::string PrioritySample::Serialize() const {
  const size_t per_row = 3 * sizeof(int64_t) + sizeof(double) * columns_;
  std::string bytes(entries_.size() * per_row, '\0');
  char* at = bytes.data();
  for (const Entry& e : entries_) {
    const int64_t head[3] = {static_cast<int64_t>(e.key), e.shard, e.line};
    std::memcpy(at, head, sizeof(head));
    std::memcpy(at + sizeof(head), rows_.row(e.slot).data(),
                sizeof(double) * columns_);
    at += per_row;
  }
  return bytes;
}

void PrioritySample::Merge(const std::string& bytes) {
  const size_t per_row = 3 * sizeof(int64_t) + sizeof(double) * columns_;
  if (bytes.size() % per_row != 0)
    throw InputError("a process sent a sample of another width");
  std::vector<double> row(static_cast<size_t>(columns_));
  for (size_t at = 0; at < bytes.size(); at += per_row) {
    int64_t head[3];
    std::memcpy(head, bytes.data() + at, sizeof(head));
    std::memcpy(row.data(), bytes.data() + at + sizeof(head),
                sizeof(double) * columns_);
    Insert(static_cast<uint64_t>(head[0]), head[1], head[2], row.data());
  }
}

void PrioritySample::InDataOrder(RowMatrix* values,
                                 std::vector<int64_t>* lines) const {
  std::vector<Entry> order = entries_;
  std::sort(order.begin(), order.end(), [](const Entry& a, const Entry& b) {
    return a.shard != b.shard ? a.shard < b.shard : a.line < b.line;
  });
  values->resize(size(), columns_);
  lines->resize(order.size());
  for (size_t i = 0; i < order.size(); ++i) {
    values->row(static_cast<int64_t>(i)) = rows_.row(order[i].slot);
    (*lines)[i] = order[i].line;
  }
}

}  // namespace nullspace::internal
