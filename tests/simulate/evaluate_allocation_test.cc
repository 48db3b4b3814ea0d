// PolicyModel::Evaluate and Potential run inside controllers and must not
// allocate. This test replaces the global operator new/delete of the test
// binary with counting versions (forwarding to malloc/free) and checks that
// evaluating every model type, loaded from a model file as a controller
// would, performs no allocation.
//
// Limit: it counts C++ allocations (operator new); a direct std::malloc
// (Eigen's heap temporaries use it) is not seen. The models' Evaluate are
// written as plain loops over raw pointers with no Eigen temporaries.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <memory>
#include <new>
#include <string>
#include <vector>

#include "tests/test_util.h"
#include <nullspace/models/model_file.h>
#include <nullspace/models/rbf_policy.h>
#include <nullspace/models/rbf_potential.h>

namespace {
std::atomic<long> g_allocations{0};

void* CountedAllocate(std::size_t size) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}

void* CountedAllocateAligned(std::size_t size, std::align_val_t align) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  const std::size_t alignment = static_cast<std::size_t>(align);
  const std::size_t rounded = (size + alignment - 1) / alignment * alignment;
  if (void* p =
          std::aligned_alloc(alignment, rounded == 0 ? alignment : rounded)) {
    return p;
  }
  throw std::bad_alloc();
}
}  // namespace

void* operator new(std::size_t size) { return CountedAllocate(size); }
void* operator new[](std::size_t size) { return CountedAllocate(size); }
void* operator new(std::size_t size, const std::nothrow_t&) noexcept {
  try {
    return CountedAllocate(size);
  } catch (...) {
    return nullptr;
  }
}
void* operator new[](std::size_t size, const std::nothrow_t&) noexcept {
  try {
    return CountedAllocate(size);
  } catch (...) {
    return nullptr;
  }
}
void* operator new(std::size_t size, std::align_val_t align) {
  return CountedAllocateAligned(size, align);
}
void* operator new[](std::size_t size, std::align_val_t align) {
  return CountedAllocateAligned(size, align);
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept {
  std::free(p);
}
void operator delete(void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept {
  std::free(p);
}
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept {
  std::free(p);
}

namespace nullspace {
namespace {

// Writes `model` to a model file and reads it back, as a controller would.
std::shared_ptr<const PolicyModel> Reloaded(
    std::shared_ptr<const PolicyModel> model, const std::string& name) {
  ModelFile file;
  file.method = model->has_potential() ? nullspace::Method::kPotential
                                       : nullspace::Method::kPolicy;
  file.projection = nullspace::ProjectionMode::kKnown;
  file.model = std::move(model);
  const std::string path = test::TempDir() + "/" + name;
  WriteModelFile(path, file);
  return ReadModelFile(path).model;
}

GaussianRbf Basis(int k, int dim) {
  RowMatrix centres(k, dim);
  for (int i = 0; i < k; ++i) {
    for (int d = 0; d < dim; ++d)
      centres(i, d) = 0.1 * ((i * 7 + d * 3) % 11) - 0.5;
  }
  return GaussianRbf(centres, 0.4);
}

// Allocations made by `calls` evaluations of a(x) (and φ(x) when present).
long AllocationsDuringEvaluate(const PolicyModel& model, int calls) {
  const int dim = model.dim();
  double x[8] = {0.1, -0.2, 0.3, 0.05, -0.4, 0.25, 0.0, 0.6};
  double a[8];
  double sink = 0.0;
  const long before = g_allocations.load();
  for (int i = 0; i < calls; ++i) {
    x[i % dim] += 1e-3;
    model.Evaluate(x, a);
    sink += a[0];
    if (model.has_potential()) sink += model.Potential(x);
  }
  const long after = g_allocations.load();
  EXPECT_TRUE(std::isfinite(sink));
  return after - before;
}

TEST(EvaluateAllocation, CounterSeesAllocations) {
  // The counter works, so a zero below means no allocation, not no counting.
  // (Called through a volatile pointer so the compiler cannot elide it.)
  void* (*volatile allocate)(std::size_t) =
      static_cast<void* (*)(std::size_t)>(&::operator new);
  void (*volatile release)(void*) noexcept =
      static_cast<void (*)(void*) noexcept>(&::operator delete);
  const long before = g_allocations.load();
  void* p = allocate(64);
  EXPECT_EQ(g_allocations.load() - before, 1);
  release(p);
}

TEST(EvaluateAllocation, RbfPotentialEvaluateAndPotentialDoNotAllocate) {
  for (int dim : {3, 7}) {
    GaussianRbf basis = Basis(100, dim);
    VectorXd weights = VectorXd::LinSpaced(100, -1.0, 1.0);
    auto model = Reloaded(std::make_shared<RbfPotential>(basis, weights),
                          "alloc_potential.json");
    EXPECT_EQ(AllocationsDuringEvaluate(*model, 1000), 0) << "D = " << dim;
  }
}

TEST(EvaluateAllocation, RbfPolicyEvaluateDoesNotAllocate) {
  for (bool normalised : {false, true}) {
    GaussianRbf basis = Basis(50, 3);
    RowMatrix weights = RowMatrix::Constant(50, 3, 0.5);
    auto model =
        Reloaded(std::make_shared<RbfPolicy>(basis, weights, normalised),
                 "alloc_policy.json");
    EXPECT_EQ(AllocationsDuringEvaluate(*model, 1000), 0)
        << "normalised = " << normalised;
  }
}

}  // namespace
}  // namespace nullspace
