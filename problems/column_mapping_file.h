// The `columns:` key of problem files (and `evaluate --columns`): which
// columns or HDF5 datasets hold x, u, … (datasets/io/column_mapping.h,
// docs/recordings.md).
//
//   columns:
//     x: [q1, q2, q3]   # names, or a prefix (x: q → q1…qD), or an HDF5 dataset
//     u: dq             # or: derivative (velocities from x and t)
//     smooth: 5         # u: derivative only: moving-average window (odd)
//     t: time          # also traj, phi (a name) and a, N (as x)
//     dt: 0.01          # sample spacing where the data have no times
//     demos: data       # HDF5: the group of the demonstrations' groups
#ifndef NULLSPACE_PROBLEMS_COLUMN_MAPPING_FILE_H_
#define NULLSPACE_PROBLEMS_COLUMN_MAPPING_FILE_H_

#include <yaml-cpp/yaml.h>

#include <string>

#include "base/yaml_reader.h"
#include <nullspace/datasets/io/column_mapping.h>

namespace nullspace::internal {

// Parses the mapping `node` (the value of key `section`, "columns"). Errors
// name the file, line, column and key.
ColumnMapping ParseColumnMapping(const YAML::Node& node, const YamlReader& in,
                                 const std::string& section);

// Parses a mapping given as YAML text ("{x: q, u: derivative}"); `origin`
// names it in messages ("--columns").
ColumnMapping ParseColumnMappingText(const std::string& text,
                                     const std::string& origin);

}  // namespace nullspace::internal

#endif  // NULLSPACE_PROBLEMS_COLUMN_MAPPING_FILE_H_
