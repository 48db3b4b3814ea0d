#include "solvers/methods/state_index.h"

#include <glog/logging.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <nanoflann.hpp>
#include <numeric>
#include <utility>

namespace nullspace::internal {
namespace {

// nanoflann's view of the rows of a RowMatrix.
struct RowsAdaptor {
  const ConstRowMatrixRef& m;
  size_t kdtree_get_point_count() const {
    return static_cast<size_t>(m.rows());
  }
  double kdtree_get_pt(size_t index, size_t dim) const {
    return m(static_cast<Eigen::Index>(index), static_cast<Eigen::Index>(dim));
  }
  template <class Box>
  bool kdtree_get_bbox(Box&) const {
    return false;
  }
};

using KdTree = nanoflann::KDTreeSingleIndexAdaptor<
    nanoflann::L2_Simple_Adaptor<double, RowsAdaptor>, RowsAdaptor, -1, size_t>;

// Union–find with path halving.
int64_t Find(std::vector<int64_t>& parent, int64_t i) {
  while (parent[i] != i) {
    parent[i] = parent[parent[i]];
    i = parent[i];
  }
  return i;
}

}  // namespace

struct StateIndex::Tree {
  explicit Tree(const ConstRowMatrixRef& states)
      : adaptor{states},
        tree(static_cast<int>(states.cols()), adaptor,
             nanoflann::KDTreeSingleIndexAdaptorParams(16)) {}
  RowsAdaptor adaptor;
  KdTree tree;
};

StateIndex::StateIndex(const ConstRowMatrixRef& states) : states_(states) {
  CHECK_GE(states.cols(), 1);
}

StateIndex::~StateIndex() = default;

std::vector<int64_t> StateIndex::Within(const double* query,
                                        double radius) const {
  CHECK(radius >= 0.0);
  std::vector<int64_t> rows;
  if (states_.rows() == 0) return rows;
  std::call_once(built_, [&] { tree_ = std::make_unique<Tree>(states_); });
  // The tree compares squared distances with a strict '<': widen the
  // search radius a little and decide membership exactly below.
  double search = radius * radius * (1.0 + 1e-9);
  search = std::max(search, std::numeric_limits<double>::denorm_min());
  if (!std::isfinite(search)) search = std::numeric_limits<double>::max();
  std::vector<std::pair<size_t, double>> found;
  nanoflann::SearchParams params;
  params.sorted = false;
  tree_->tree.radiusSearch(query, search, found, params);
  const Eigen::Map<const Eigen::RowVectorXd> q(query, states_.cols());
  for (const auto& [index, squared] : found) {
    (void)squared;
    const auto row = states_.row(static_cast<Eigen::Index>(index));
    const bool inside = radius == 0.0 ? (row.array() == q.array()).all()
                                      : (row - q).stableNorm() <= radius;
    if (inside) rows.push_back(static_cast<int64_t>(index));
  }
  std::sort(rows.begin(), rows.end());
  return rows;
}

namespace {

// Tolerance 0: rows with exactly equal states, found by sorting the rows by
// state (ties by row), so each point's rows are a run in increasing order.
std::vector<StateGroup> GroupEqualStates(const ConstRowMatrixRef& x) {
  const int64_t n = x.rows();
  const Eigen::Index dim = x.cols();
  std::vector<int64_t> order(static_cast<size_t>(n));
  std::iota(order.begin(), order.end(), int64_t{0});
  std::sort(order.begin(), order.end(), [&](int64_t a, int64_t b) {
    const double* ra = x.row(a).data();
    const double* rb = x.row(b).data();
    for (Eigen::Index d = 0; d < dim; ++d) {
      if (ra[d] != rb[d]) return ra[d] < rb[d];
    }
    return a < b;
  });
  std::vector<StateGroup> groups;
  for (int64_t i = 0; i < n;) {
    int64_t j = i + 1;
    while (j < n && x.row(order[j]) == x.row(order[i])) ++j;
    StateGroup g;
    g.rows.assign(order.begin() + i, order.begin() + j);
    g.state = x.row(order[i]).transpose();
    groups.push_back(std::move(g));
    i = j;
  }
  // In order of their first row, as the search below gives them.
  std::sort(groups.begin(), groups.end(),
            [](const StateGroup& a, const StateGroup& b) {
              return a.rows[0] < b.rows[0];
            });
  return groups;
}

}  // namespace

std::vector<StateGroup> GroupStates(const StateIndex& index, double tolerance) {
  CHECK(tolerance >= 0.0);
  const ConstRowMatrixRef& x = index.states();
  if (tolerance == 0.0) return GroupEqualStates(x);
  const int64_t n = x.rows();
  std::vector<int64_t> parent(static_cast<size_t>(n));
  std::iota(parent.begin(), parent.end(), int64_t{0});
  // A row with exactly the state of an earlier query would find the same
  // rows: skip it (keeps many repeats of one state linear, not quadratic).
  std::vector<char> covered(static_cast<size_t>(n), 0);
  for (int64_t i = 0; i < n; ++i) {
    if (covered[i]) continue;
    for (int64_t j : index.Within(x.row(i).data(), tolerance)) {
      if (x.row(j) == x.row(i)) covered[j] = 1;
      const int64_t a = Find(parent, i);
      const int64_t b = Find(parent, j);
      if (a != b) parent[std::max(a, b)] = std::min(a, b);
    }
  }
  // Roots are the smallest row of each component, so groups come out in
  // order of their first row.
  std::vector<int64_t> group_of(static_cast<size_t>(n), -1);
  std::vector<StateGroup> groups;
  for (int64_t i = 0; i < n; ++i) {
    const int64_t root = Find(parent, i);
    if (group_of[root] < 0) {
      group_of[root] = static_cast<int64_t>(groups.size());
      groups.emplace_back();
    }
    groups[group_of[root]].rows.push_back(i);
  }
  for (StateGroup& g : groups) {
    g.state = VectorXd::Zero(x.cols());
    for (int64_t r : g.rows) g.state += x.row(r).transpose();
    g.state /= static_cast<double>(g.rows.size());
    // Exactly equal states keep their exact value (a mean can round).
    if (tolerance == 0.0 || g.rows.size() == 1) {
      g.state = x.row(g.rows[0]).transpose();
    }
    // The diameter (largest distance between two rows); for very large
    // groups its upper bound 2·max‖x_r − state‖.
    if (tolerance == 0.0) {
      // Equal states: extent 0.
    } else if (g.rows.size() <= 4096) {
      for (size_t i = 0; i < g.rows.size(); ++i) {
        for (size_t j = 0; j < i; ++j) {
          g.extent = std::max(
              g.extent, (x.row(g.rows[i]) - x.row(g.rows[j])).stableNorm());
        }
      }
    } else {
      for (int64_t r : g.rows) {
        g.extent = std::max(
            g.extent, 2.0 * (x.row(r).transpose() - g.state).stableNorm());
      }
    }
  }
  return groups;
}

}  // namespace nullspace::internal
