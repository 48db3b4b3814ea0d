// HDF5 recordings (docs/recordings.md): a file of named datasets, either one
// group per demonstration as robomimic stores them
// (`data/demo_0/obs/joint_pos`, `data/demo_0/actions`, …) or one flat table.
// The problem file's `columns:` mapping names the datasets, relative to each
// demonstration's group (`x: obs/joint_pos`, `u: actions`, or a list whose
// datasets are joined column by column), or from the file's root when they
// start with '/'. Without a mapping the datasets are `x`, `u`, `N`, `a`, `t`,
// `traj`, `phi`, as the CSV columns are named.
//
// Each demonstration becomes one trajectory: `traj` is the number its
// group's name ends in (demo_7 → 7; its position when the names do not all
// end in distinct numbers), and the demonstrations are read in the names'
// natural order (demo_0, demo_1, …, demo_10). `t` is a dataset when one is
// named (or `t` exists), else the sample index × `columns.dt` (1 by default)
// within each demonstration. Without the demonstrations' group
// (`columns.demos`, default `data`) the file's root is one table.
//
// Every problem — not HDF5, a missing dataset, a rank or shape that does not
// fit, values that are not floating-point, lengths that differ, NaN — is one
// InputError naming the file and the dataset. HDF5's own error printing is
// off while the file is read.
#ifndef NULLSPACE_DATASETS_IO_HDF5_READER_H_
#define NULLSPACE_DATASETS_IO_HDF5_READER_H_

#include <string>

#include <nullspace/datasets/dataset.h>
#include <nullspace/datasets/io/column_mapping.h>

namespace nullspace {

// True when the file starts with the HDF5 signature (at byte 0 or after a
// user block of 512, 1024, 2048, … bytes); false for anything else,
// unreadable files and anything not a regular file (a FIFO, "-") included,
// without opening them.
bool IsHdf5File(const std::string& path);

// Reads an HDF5 recording. `required` as for DatasetFromCsv (u is not
// required when `mapping.derivative()`). Throws InputError.
Dataset ReadHdf5Dataset(const std::string& path, const ColumnMapping& mapping,
                        const DatasetRequirements& required);

}  // namespace nullspace

#endif  // NULLSPACE_DATASETS_IO_HDF5_READER_H_
