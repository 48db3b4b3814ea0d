#include "datasets/io/recording.h"

#include <sys/stat.h>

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

namespace {

// Rows whose N columns are read when the solve does not use them.
constexpr int64_t kProjectionSampleRows = 1000;

// N{row}_{col}, indices from 1.
bool IsProjectionColumn(const std::string& name) {
  const size_t underscore = name.find('_');
  auto digits = [&](size_t from, size_t to) {
    return to > from && name.find_first_not_of("0123456789", from) >= to;
  };
  return name.size() >= 4 && name[0] == 'N' &&
         underscore != std::string::npos && digits(1, underscore) &&
         digits(underscore + 1, name.size());
}

// A regular file can be opened again (a FIFO's data would be gone).
bool IsRegularFile(const std::string& path) {
  struct stat info;
  return stat(path.c_str(), &info) == 0 && S_ISREG(info.st_mode);
}

// A CSV file's table. With `projection_unused` its N columns are skipped
// and renamed "" (the data set has no N), and `sample` gets the table of
// its first rows with them, where there are N columns and the file can be
// read twice (a regular file).
CsvTable ReadCsvRecording(const std::string& path, const ColumnMapping& mapping,
                          int threads, bool projection_unused,
                          CsvTable* sample) {
  CsvReader reader(path);
  reader.set_threads(threads);
  MappedHeader header = MapCsvHeader(reader.columns(), mapping, path);
  bool skipped = false;
  if (projection_unused) {
    for (size_t c = 0; c < header.columns.size(); ++c) {
      if (!IsProjectionColumn(header.columns[c])) continue;
      header.skip[c] = true;
      header.columns[c].clear();
      skipped = true;
    }
  }
  reader.SkipColumns(header.skip);
  CsvTable read = ReadCsv(&reader);
  read.columns = std::move(header.columns);
  if (skipped && IsRegularFile(path)) {
    CsvReader first(path);
    std::vector<std::string> columns;
    MapCsvReader(&first, mapping, &columns);
    sample->path = path;
    sample->header_line = first.header_line();
    try {
      first.Read(kProjectionSampleRows, &sample->values, &sample->lines);
      sample->columns = std::move(columns);
    } catch (const InputError&) {
      *sample = CsvTable();
    }
  }
  return read;
}

}  // namespace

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
    CsvTable sample;
    const CsvTable table = ReadCsvRecording(
        path, mapping, required.threads, required.projection_unused, &sample);
    data = DatasetFromCsv(table, reading);
    if (data.size() == 0) {
      ThrowInputError(path,
                      "no samples: the file has a header but no data rows");
    }
    // Unreadable N columns only lose the check: the solve does not use them.
    if (sample.values.rows() > 0) {
      try {
        data.projection_sample = DatasetFromCsv(sample, reading).projection;
      } catch (const InputError&) {
      }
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
