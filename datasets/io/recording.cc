#include "datasets/io/recording.h"

#include <nullspace/base/error.h>
#include <nullspace/datasets/io/hdf5_reader.h>
#include <nullspace/datasets/io/velocity_estimate.h>

namespace nullspace {

void MapCsvReader(CsvReader* reader, const ColumnMapping& mapping,
                  std::vector<std::string>* columns) {
  const MappedHeader header =
      MapCsvHeader(reader->columns(), mapping, reader->path());
  reader->SkipColumns(header.skip);
  *columns = header.columns;
}

Dataset ReadRecording(const std::string& path,
                      const DatasetRequirements& required,
                      const ColumnMapping& mapping) {
  DatasetRequirements reading = required;
  if (mapping.derivative()) reading.u = false;
  Dataset data;
  if (IsHdf5File(path)) {
    data = ReadHdf5Dataset(path, mapping, reading);
  } else {
    // The reader (and its buffer) goes before the data set is built.
    const CsvTable table = [&] {
      CsvReader reader(path);
      reader.set_threads(required.threads);
      std::vector<std::string> columns;
      MapCsvReader(&reader, mapping, &columns);
      CsvTable read = ReadCsv(&reader);
      read.columns = std::move(columns);
      return read;
    }();
    data = DatasetFromCsv(table, reading);
    if (data.size() == 0) {
      ThrowInputError(path,
                      "no samples: the file has a header but no data rows");
    }
    if (mapping.dt) {
      const MappingOrigin& where = mapping.dt_origin;
      if (data.has_t()) {
        ThrowInputError(where.path, where.line, where.column,
                        "'" + where.key + "' is given, but " + path +
                            " has a time column: use one of them");
      }
      // Sample index × dt within each trajectory.
      data.t.resize(data.size());
      int64_t index = 0;
      for (int64_t n = 0; n < data.size(); ++n) {
        const bool fresh =
            n == 0 ||
            (data.has_traj() && data.traj[static_cast<size_t>(n)] !=
                                    data.traj[static_cast<size_t>(n - 1)]);
        index = fresh ? 0 : index + 1;
        data.t(n) = static_cast<double>(index) * *mapping.dt;
      }
    }
  }
  if (mapping.derivative()) {
    if (!data.has_t()) {
      const MappingOrigin& where = mapping.u.origin;
      ThrowInputError(where.path, where.line, where.column,
                      "'" + where.key +
                          ": derivative' needs the sample times, "
                          "and " +
                          path +
                          " has no 't' column: name it "
                          "(columns.t) or give the spacing (columns.dt)");
    }
    data.u = EstimateVelocities(data, mapping.smooth);
  }
  return data;
}

}  // namespace nullspace
