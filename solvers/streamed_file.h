// The two passes every streamed solve makes over a data file too large to
// hold (solvers/streaming_solve.h for `potential`,
// solvers/methods/policy_streaming.h for `policy`):
//
//   pass 1 (ReadReservoir): read the file in chunks (datasets/io/csv.h
//          CsvReader), validate every row, keep a fixed-seed reservoir
//          sample (Algorithm R) of at most `reservoir` rows in file order
//          and the statistics of the whole file;
//   pass 2 (ChunkStream): read it again chunk by chunk, the next chunk
//          parsed on another thread while the caller uses the current one.
//
// With projection: robot every chunk's N is computed from the URDF.
//
//   StreamedFile file = ReadReservoir(spec, options);
//   ChunkStream chunks(spec, file);
//   while (std::unique_ptr<Dataset> chunk = chunks.Next()) { ... }
#ifndef NULLSPACE_SOLVERS_STREAMED_FILE_H_
#define NULLSPACE_SOLVERS_STREAMED_FILE_H_

#include <cstdint>
#include <future>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include <nullspace/datasets/dataset.h>
#include <nullspace/datasets/io/csv.h>
#include <nullspace/datasets/robot/robot_projector.h>
#include <nullspace/problems/problem_file.h>
#include <nullspace/solvers/streaming_solve.h>

namespace nullspace {

struct StreamedFile {
  Dataset sample;  // the reservoir, validated, in file order
  DatasetRequirements required;
  std::unique_ptr<RobotProjector> robot;  // projection: robot, else null
  std::vector<std::string> columns;       // the header renamed by the mapping
  int64_t chunk_rows = 0;
  int64_t total = 0;       // samples in the file
  int dim = 0;             // D
  double traces = 0.0;     // Σ trace N_n (with N columns)
  double largest_u = 0.0;  // max ‖u_n‖
  double squared_u = 0.0;  // Σ ‖u_n‖²
  double seconds = 0.0;    // pass 1's wall time
};

// Pass 1. Throws InputError for a bad row (file and line), an empty file,
// magnitudes out of range (CheckDataScale) or a file without u columns.
StreamedFile ReadReservoir(const ProblemSpec& spec,
                           const StreamingOptions& options);

// After pass 1 of a fit with a projection (potential, policy): resolves
// `projection: auto` on the reservoir, checks the N columns (known), that
// some u is non-zero (else `zero_actions` as the error) and the reservoir
// by the in-memory training rules, and makes pass 2 require N when known.
// Returns whether the projection is known (or robot).
bool ResolveStreamedProjection(const ProblemSpec& spec,
                               const std::string& zero_actions,
                               StreamedFile* file);

// The model file's "training" entries every streamed fit shares.
void RecordStreamedTraining(const StreamedFile& file, nlohmann::json* training);

// Pass 2: the file's chunks in order, each a validated Dataset.
class ChunkStream {
 public:
  // `file` must outlive the stream.
  ChunkStream(const ProblemSpec& spec, const StreamedFile& file);
  ~ChunkStream();
  ChunkStream(const ChunkStream&) = delete;
  ChunkStream& operator=(const ChunkStream&) = delete;
  // The next chunk; null at the end of the file. Rethrows the reader's
  // InputError.
  std::unique_ptr<Dataset> Next();

 private:
  void Prefetch();
  const StreamedFile& file_;
  std::unique_ptr<CsvReader> reader_;
  std::vector<std::string> columns_;
  int threads_;
  std::future<std::unique_ptr<Dataset>> next_;
};

}  // namespace nullspace

#endif  // NULLSPACE_SOLVERS_STREAMED_FILE_H_
