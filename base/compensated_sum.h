// Sums of many parts in double-double arithmetic (Knuth's TwoSum): ~106
// bits, so the total, rounded to double, is the same whatever order and
// grouping the parts are added in (unless the exact total lies within
// ~2⁻¹⁰⁴ of a rounding boundary). That is what makes the normal equations
// summed over P processes equal the one-process sums (docs/scaling.md):
// plain double sums differ in the last bits, and a ridge system with
// λ ~ 1e-17 turns that into 5e-8 in the predictions (measured, 10⁷ samples).
//
//   CompensatedSum sum(n);
//   for each part: sum.Add(0, part.data(), n);
//   std::vector<double> total = sum.Rounded();
#ifndef NULLSPACE_BASE_COMPENSATED_SUM_H_
#define NULLSPACE_BASE_COMPENSATED_SUM_H_

#include <cstddef>
#include <cstdint>
#include <vector>

namespace nullspace::internal {

// (hi, lo) += (value_hi, value_lo), both double-double numbers.
inline void AddDoubleDouble(double* hi, double* lo, double value_hi,
                            double value_lo) {
  const double s = *hi + value_hi;
  const double v = s - *hi;
  const double e = (*hi - (s - v)) + (value_hi - v);
  const double t = e + *lo + value_lo;
  *hi = s + t;
  *lo = t - (*hi - s);
}

class CompensatedSum {
 public:
  explicit CompensatedSum(int64_t n = 0)
      : hi_(static_cast<size_t>(n), 0.0), lo_(static_cast<size_t>(n), 0.0) {}

  int64_t size() const { return static_cast<int64_t>(hi_.size()); }
  // Adds values[0..count) to entries [at, at + count).
  void Add(int64_t at, const double* values, int64_t count) {
    for (int64_t i = 0; i < count; ++i) {
      const size_t k = static_cast<size_t>(at + i);
      AddDoubleDouble(&hi_[k], &lo_[k], values[i], 0.0);
    }
  }
  // [hi…, lo…] (2 × size doubles), to send to another process.
  std::vector<double> Packed() const {
    std::vector<double> packed = hi_;
    packed.insert(packed.end(), lo_.begin(), lo_.end());
    return packed;
  }
  // The totals rounded to double.
  std::vector<double> Rounded() const {
    std::vector<double> total(hi_.size());
    for (size_t k = 0; k < hi_.size(); ++k) total[k] = hi_[k] + lo_[k];
    return total;
  }

 private:
  std::vector<double> hi_, lo_;
};

// Rounded totals of a Packed() vector of `count` double-double entries.
inline std::vector<double> RoundPacked(const std::vector<double>& packed,
                                       int64_t count) {
  std::vector<double> total(static_cast<size_t>(count));
  for (int64_t k = 0; k < count; ++k)
    total[static_cast<size_t>(k)] =
        packed[static_cast<size_t>(k)] + packed[static_cast<size_t>(count + k)];
  return total;
}

}  // namespace nullspace::internal

#endif  // NULLSPACE_BASE_COMPENSATED_SUM_H_
