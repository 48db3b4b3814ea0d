#include "solvers/chunk_dataset.h"

namespace nullspace::internal {

Dataset ChunkDataset(const CsvTable& table, const DatasetRequirements& required,
                     const RobotProjector* robot, int threads) {
  Dataset data = DatasetFromCsv(table, required);
  if (robot != nullptr) robot->Fill(&data, threads);
  return data;
}

}  // namespace nullspace::internal
