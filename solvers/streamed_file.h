// The two passes every streamed solve makes over data too large to hold
// (solvers/streaming_solve.h for `potential`,
// solvers/methods/policy_streaming.h for `policy`,
// solvers/methods/integrate_streaming.h for `integrate`), on one process or
// spread over the processes of World() (base/communicator.h, docs/scaling.md):
//
//   pass 1 (ReadReservoir): each process reads its share of the shards
//          (datasets/io/shards.h ShardsOfProcess: whole shards) in chunks,
//          validates every row and keeps a sample that does not depend on
//          the split — rows with the smallest seeded keys
//          (datasets/priority_sample.h), or whole trajectories for
//          `integrate` (datasets/trajectory_sample.h). The statistics are
//          reduced (Σ in double-double, so they do not depend on P either),
//          the samples merged on rank 0, and a trajectory in shards of two
//          processes is an error (datasets/trajectory_owners.h).
//   pass 2 (ChunkStream): each process reads its shards again chunk by
//          chunk, the next chunk parsed on another thread while the caller
//          uses the current one; a chunk never spans two shards. The caller
//          sums with solvers/linalg/reduced_normal_equations.h.
//
// Every step that can fail on some processes only runs inside
// World().Agree, so all fail together with one message. With projection:
// robot every chunk's N is computed from the URDF.
//
//   StreamedFile file = ReadReservoir(spec, options);
//   World().Agree([&] { if (rank 0) search on file.sample; });
//   ChunkStream chunks(spec, file);
//   while (std::unique_ptr<Dataset> chunk = chunks.Next()) { ... }
#ifndef NULLSPACE_SOLVERS_STREAMED_FILE_H_
#define NULLSPACE_SOLVERS_STREAMED_FILE_H_

#include <cstdint>
#include <future>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include <nullspace/base/matrix.h>
#include <nullspace/datasets/dataset.h>
#include <nullspace/datasets/io/shards.h>
#include <nullspace/datasets/robot/robot_projector.h>
#include <nullspace/problems/problem_file.h>
#include <nullspace/solvers/streaming_solve.h>

namespace nullspace {

struct StreamedFile {
  Dataset sample;  // on rank 0: the sample, validated, in data order
  DatasetRequirements required;
  std::unique_ptr<RobotProjector> robot;  // projection: robot, else null
  std::vector<std::string> columns;       // the first shard's header, mapped
  std::vector<std::string> files;         // every shard
  std::pair<int, int> mine{0, 0};  // this process' shards [first, second)
  int64_t chunk_rows = 0;
  int64_t total = 0;       // samples in every shard
  int dim = 0;             // D
  double traces = 0.0;     // Σ trace N_n (with N columns)
  double largest_u = 0.0;  // max ‖u_n‖ (ActionNorms)
  double squared_u = 0.0;  // Σ ‖u_n‖²
  double seconds = 0.0;    // pass 1's wall time
};

// Pass 1, on every process. Throws InputError (a SharedError on several
// processes) for a bad row (file and line), a trajectory in two shards, no
// samples, magnitudes out of range (CheckDataScale) or no u columns;
// `integrate` without a traj column.
StreamedFile ReadReservoir(const ProblemSpec& spec,
                           const StreamingOptions& options);

// On rank 0, after pass 1 of a fit with a projection (potential, policy):
// resolves `projection: auto` on the sample, checks the N columns (known),
// that some u is non-zero (else `zero_actions` as the error) and the
// sample by the in-memory training rules. Returns whether the projection
// is known (or robot); UseProjection then tells every process.
bool ResolveStreamedProjection(const ProblemSpec& spec,
                               const std::string& zero_actions,
                               StreamedFile* file);
// On every process: rank 0's `*known` (from ResolveStreamedProjection),
// and pass 2 then requires N when known.
void UseProjection(bool* known, StreamedFile* file);

// "processes: P (mpirun), S shards, rank 0 reads R\n" on several
// processes, else empty.
std::string DescribeProcesses(const StreamedFile& file);
// Why the solve was streamed, for the report and the model file.
std::string StreamedReason();

// The model file's "training" entries every streamed fit shares.
void RecordStreamedTraining(const StreamedFile& file, nlohmann::json* training);

// Rank 0's matrix on every process (World()).
void BroadcastMatrix(RowMatrix* m);
void BroadcastMatrix(MatrixXd* m);

// Pass 2: this process' shards' chunks in order, each a validated Dataset.
class ChunkStream {
 public:
  // `file` must outlive the stream.
  ChunkStream(const ProblemSpec& spec, const StreamedFile& file);
  ~ChunkStream();
  ChunkStream(const ChunkStream&) = delete;
  ChunkStream& operator=(const ChunkStream&) = delete;
  // The next chunk; null at the end of the data. Rethrows the reader's
  // InputError.
  std::unique_ptr<Dataset> Next();

 private:
  void Prefetch();
  const StreamedFile& file_;
  std::unique_ptr<ShardReader> reader_;
  int threads_;
  std::future<std::unique_ptr<Dataset>> next_;
};

}  // namespace nullspace

#endif  // NULLSPACE_SOLVERS_STREAMED_FILE_H_
