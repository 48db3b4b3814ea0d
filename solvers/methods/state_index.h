// A k-d tree over the states x of a data set (rows of an N×D matrix), for
// the methods that look at several observations "at the same state": Euclid
// reconstruction (Theorem 3.1) and the largest-norm rule (Lemma 3.1).
//
// `GroupStates` splits the rows into points: two rows belong to the same
// point when their states differ by at most `tolerance` (Euclidean
// distance), closed transitively (connected components of that relation), so
// the grouping depends neither on the row order nor on a sort. With
// tolerance 0 only exactly equal states are grouped. Candidates come from a
// nanoflann radius search and are then checked exactly, so rounding in the
// tree's squared distances never merges or splits a point.
//
// Usage:
//   StateIndex index(data.x);
//   std::vector<StateGroup> points = GroupStates(index, spec.tolerance);
#ifndef NULLSPACE_SOLVERS_METHODS_STATE_INDEX_H_
#define NULLSPACE_SOLVERS_METHODS_STATE_INDEX_H_

#include <cstdint>
#include <memory>
#include <mutex>
#include <vector>

#include <nullspace/base/matrix.h>

namespace nullspace::internal {

// Invariant: `states` outlives the index and is not modified while it lives.
class StateIndex {
 public:
  explicit StateIndex(const ConstRowMatrixRef& states);
  ~StateIndex();
  StateIndex(const StateIndex&) = delete;
  StateIndex& operator=(const StateIndex&) = delete;

  const ConstRowMatrixRef& states() const { return states_; }

  // Rows whose state is within `radius` (Euclidean, inclusive) of `query`
  // (D values), in increasing row order. radius 0: exactly equal states.
  std::vector<int64_t> Within(const double* query, double radius) const;

 private:
  struct Tree;
  const ConstRowMatrixRef states_;
  // Built on the first Within: GroupStates with tolerance 0 sorts instead.
  mutable std::once_flag built_;
  mutable std::unique_ptr<Tree> tree_;
};

// One point: the rows seen at (about) the same state.
struct StateGroup {
  std::vector<int64_t> rows;  // increasing
  VectorXd state;             // mean of the rows' states
  // Largest distance between two rows' states (for groups over 4096 rows an
  // upper bound); > tolerance only through chaining (a–b and b–c close, a–c
  // not).
  double extent = 0.0;
};

// Groups the rows into points as described above. Groups are ordered by
// their first row. tolerance must be >= 0 (CHECKed). With tolerance 0 the
// rows are sorted by state instead of searched (O(N log N), no tree).
std::vector<StateGroup> GroupStates(const StateIndex& index, double tolerance);

}  // namespace nullspace::internal

#endif  // NULLSPACE_SOLVERS_METHODS_STATE_INDEX_H_
