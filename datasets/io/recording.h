// Reading a recording as a Dataset: a CSV file (any of its separators) or an
// HDF5 file (recognised by its signature, not its name), the problem file's
// column mapping applied, times from `columns.dt` where the data have none,
// and velocities estimated when `u: derivative` (docs/recordings.md).
#ifndef NULLSPACE_DATASETS_IO_RECORDING_H_
#define NULLSPACE_DATASETS_IO_RECORDING_H_

#include <string>

#include <nullspace/datasets/dataset.h>
#include <nullspace/datasets/io/column_mapping.h>
#include <nullspace/datasets/io/csv.h>

namespace nullspace {

// ReadDataset with a mapping; at least one sample is required. Throws
// InputError naming the data file (and line), or the problem file and key
// for a mapping that does not fit the data.
Dataset ReadRecording(const std::string& path,
                      const DatasetRequirements& required,
                      const ColumnMapping& mapping);

// Opens a CSV file for reading in chunks with `mapping`: the unused columns
// skipped, and `*columns` set to the renamed header to put in each chunk's
// CsvTable before DatasetFromCsv (the streaming solver's reader).
void MapCsvReader(CsvReader* reader, const ColumnMapping& mapping,
                  std::vector<std::string>* columns);

}  // namespace nullspace

#endif  // NULLSPACE_DATASETS_IO_RECORDING_H_
