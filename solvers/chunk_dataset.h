// A chunk of streamed rows (solvers/streaming_solve.h, solvers/streamed_file.h)
// as a validated Dataset.
#ifndef NULLSPACE_SOLVERS_CHUNK_DATASET_H_
#define NULLSPACE_SOLVERS_CHUNK_DATASET_H_

#include <nullspace/datasets/dataset.h>
#include <nullspace/datasets/io/csv.h>
#include <nullspace/datasets/robot/robot_projector.h>

namespace nullspace::internal {

// DatasetFromCsv, then every sample's N from the robot when `robot` is not
// null (projection: robot), on `threads` threads.
Dataset ChunkDataset(const CsvTable& table, const DatasetRequirements& required,
                     const RobotProjector* robot, int threads);

}  // namespace nullspace::internal

#endif  // NULLSPACE_SOLVERS_CHUNK_DATASET_H_
