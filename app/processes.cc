#include "app/processes.h"

#include <algorithm>
#include <climits>
#include <cstdlib>
#include <string>
#include <vector>

#include "base/compensated_sum.h"
#include "solvers/linalg/blas.h"

#ifdef NULLSPACE_WITH_MPI
#include <mpi.h>
#endif

namespace nullspace {

using internal::AddDoubleDouble;
using internal::Communicator;
using internal::SetBlasThreads;
using internal::SetWorld;
using internal::SharedError;

namespace {

#ifdef NULLSPACE_WITH_MPI

// World() over MPI_COMM_WORLD: point-to-point messages in a fixed pattern,
// so sums are added in the same order on every run with the same P.
class MpiCommunicator : public Communicator {
 public:
  MpiCommunicator() {
    MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
    MPI_Comm_size(MPI_COMM_WORLD, &size_);
  }
  int rank() const override { return rank_; }
  int size() const override { return size_; }

  void SumToRoot(double* values, int64_t count) override {
    Tree(values, count, [&](const double* other) {
      for (int64_t i = 0; i < count; ++i) values[i] += other[i];
    });
  }
  void CompensatedSumToRoot(double* packed, int64_t count) override {
    Tree(packed, 2 * count, [&](const double* other) {
      for (int64_t i = 0; i < count; ++i) {
        AddDoubleDouble(&packed[i], &packed[count + i], other[i],
                        other[count + i]);
      }
    });
  }

  void Broadcast(std::vector<double>* values) override {
    long long n = static_cast<long long>(values->size());
    MPI_Bcast(&n, 1, MPI_LONG_LONG, 0, MPI_COMM_WORLD);
    values->resize(static_cast<size_t>(n));
    for (long long at = 0; at < n; at += kPiece) {
      MPI_Bcast(values->data() + at, static_cast<int>(std::min(kPiece, n - at)),
                MPI_DOUBLE, 0, MPI_COMM_WORLD);
    }
  }
  void Broadcast(std::string* bytes) override { BroadcastFrom(0, bytes); }

  std::vector<std::string> GatherToRoot(const std::string& mine) override {
    const int bytes = static_cast<int>(mine.size());
    std::vector<int> sizes(static_cast<size_t>(size_));
    MPI_Gather(&bytes, 1, MPI_INT, sizes.data(), 1, MPI_INT, 0, MPI_COMM_WORLD);
    std::vector<int> offsets(static_cast<size_t>(size_), 0);
    std::string all;
    if (rank_ == 0) {
      long long total = 0;
      for (int r = 0; r < size_; ++r) {
        offsets[static_cast<size_t>(r)] = static_cast<int>(total);
        total += sizes[static_cast<size_t>(r)];
      }
      if (total > INT_MAX) throw InputError("gather: more than 2 GiB");
      all.resize(static_cast<size_t>(total));
    }
    MPI_Gatherv(mine.data(), bytes, MPI_BYTE, all.data(), sizes.data(),
                offsets.data(), MPI_BYTE, 0, MPI_COMM_WORLD);
    std::vector<std::string> parts;
    if (rank_ == 0) {
      for (int r = 0; r < size_; ++r) {
        parts.push_back(all.substr(offsets[static_cast<size_t>(r)],
                                   sizes[static_cast<size_t>(r)]));
      }
    }
    return parts;
  }

 protected:
  bool AnyFailed(bool failed, std::string* message) override {
    const int mine = failed ? rank_ : size_;
    int lowest = size_;
    MPI_Allreduce(&mine, &lowest, 1, MPI_INT, MPI_MIN, MPI_COMM_WORLD);
    if (lowest == size_) return false;
    BroadcastFrom(lowest, message);
    return true;
  }

 private:
  static constexpr long long kPiece = 1 << 26;  // doubles per message

  // Binary tree: at step s, rank r (a multiple of 2s) combines rank r+s's
  // partial result into its own; the pattern depends on P alone.
  template <typename Combine>
  void Tree(double* values, int64_t count, Combine combine) {
    std::vector<double> other;
    for (int step = 1; step < size_; step *= 2) {
      if (rank_ % (2 * step) == step) {
        Send(values, count, rank_ - step);
        return;
      }
      if (rank_ % (2 * step) == 0 && rank_ + step < size_) {
        other.resize(static_cast<size_t>(count));
        Receive(other.data(), count, rank_ + step);
        combine(other.data());
      }
    }
  }

  void Send(const double* values, int64_t count, int to) {
    for (int64_t at = 0; at < count; at += kPiece) {
      MPI_Send(values + at,
               static_cast<int>(std::min<int64_t>(kPiece, count - at)),
               MPI_DOUBLE, to, 0, MPI_COMM_WORLD);
    }
  }
  void Receive(double* values, int64_t count, int from) {
    for (int64_t at = 0; at < count; at += kPiece) {
      MPI_Recv(values + at,
               static_cast<int>(std::min<int64_t>(kPiece, count - at)),
               MPI_DOUBLE, from, 0, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    }
  }
  void BroadcastFrom(int root, std::string* bytes) {
    long long n = static_cast<long long>(bytes->size());
    MPI_Bcast(&n, 1, MPI_LONG_LONG, root, MPI_COMM_WORLD);
    bytes->resize(static_cast<size_t>(n));
    MPI_Bcast(bytes->data(), static_cast<int>(n), MPI_BYTE, root,
              MPI_COMM_WORLD);
  }

  int rank_ = 0;
  int size_ = 1;
};

// mpirun (Open MPI), or a PMI/PMIx launcher such as Slurm's srun.
bool StartedByLauncher() {
  return std::getenv("OMPI_COMM_WORLD_SIZE") != nullptr ||
         std::getenv("PMIX_RANK") != nullptr ||
         std::getenv("PMI_RANK") != nullptr;
}

#endif  // NULLSPACE_WITH_MPI

}  // namespace

Processes::Processes(int* argc, char*** argv) {
#ifdef NULLSPACE_WITH_MPI
  if (!StartedByLauncher()) return;
  MPI_Init(argc, argv);
  world_ = std::make_unique<MpiCommunicator>();
  SetWorld(world_.get());
  // mpirun binds each process to a core, and OpenBLAS then starts one
  // thread, where a plain run has one per core: set the plain run's count
  // so that rank 0's Cholesky factors round as in a plain run.
  // OPENBLAS_NUM_THREADS set by the user wins.
  if (world_->size() > 1 && std::getenv("OPENBLAS_NUM_THREADS") == nullptr)
    SetBlasThreads(0);
#else
  (void)argc;
  (void)argv;
#endif
}

Processes::~Processes() {
#ifdef NULLSPACE_WITH_MPI
  if (world_ == nullptr) return;
  SetWorld(nullptr);
  world_.reset();
  MPI_Finalize();
#endif
}

bool Processes::PrintsError(const std::exception& e) const {
  if (world_ == nullptr || world_->size() == 1) return true;
  return world_->rank() == 0 || dynamic_cast<const SharedError*>(&e) == nullptr;
}

void Processes::EndJobAfter(const std::exception& e) {
#ifdef NULLSPACE_WITH_MPI
  if (world_ == nullptr || world_->size() == 1) return;
  if (dynamic_cast<const SharedError*>(&e) != nullptr) return;
  MPI_Abort(MPI_COMM_WORLD, 1);
#else
  (void)e;
#endif
}

}  // namespace nullspace
