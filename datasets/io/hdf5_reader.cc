#include "datasets/io/hdf5_reader.h"

#include <hdf5.h>
#include <sys/stat.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <set>
#include <vector>

#include <nullspace/base/error.h>

namespace nullspace {
namespace {

// Closes an HDF5 identifier when it goes out of scope.
class Handle {
 public:
  Handle(hid_t id, herr_t (*close)(hid_t)) : id_(id), close_(close) {}
  ~Handle() {
    if (id_ >= 0) close_(id_);
  }
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  hid_t get() const { return id_; }
  bool ok() const { return id_ >= 0; }

 private:
  hid_t id_;
  herr_t (*close_)(hid_t);
};

// HDF5 prints its error stack to stderr by default; errors here become one
// InputError instead. The previous handler comes back afterwards, so a host
// program's own HDF5 settings are kept.
class QuietHdf5 {
 public:
  QuietHdf5() {
    H5Eget_auto2(H5E_DEFAULT, &function_, &data_);
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  }
  ~QuietHdf5() { H5Eset_auto2(H5E_DEFAULT, function_, data_); }
  QuietHdf5(const QuietHdf5&) = delete;
  QuietHdf5& operator=(const QuietHdf5&) = delete;

 private:
  H5E_auto2_t function_ = nullptr;
  void* data_ = nullptr;
};

// "demo_10" after "demo_9": digit runs compare as numbers.
bool NaturalLess(const std::string& a, const std::string& b) {
  size_t i = 0, j = 0;
  while (i < a.size() && j < b.size()) {
    const bool da = std::isdigit(static_cast<unsigned char>(a[i])) != 0;
    const bool db = std::isdigit(static_cast<unsigned char>(b[j])) != 0;
    if (da && db) {
      size_t ei = i, ej = j;
      while (ei < a.size() && std::isdigit(static_cast<unsigned char>(a[ei])))
        ++ei;
      while (ej < b.size() && std::isdigit(static_cast<unsigned char>(b[ej])))
        ++ej;
      size_t zi = i, zj = j;  // leading zeros do not count
      while (zi + 1 < ei && a[zi] == '0') ++zi;
      while (zj + 1 < ej && b[zj] == '0') ++zj;
      if (ei - zi != ej - zj) return ei - zi < ej - zj;
      const int order = a.compare(zi, ei - zi, b, zj, ej - zj);
      if (order != 0) return order < 0;
      i = ei;
      j = ej;
    } else {
      if (a[i] != b[j]) return a[i] < b[j];
      ++i;
      ++j;
    }
  }
  return a.size() - i < b.size() - j;
}

// The number a name ends in ("demo_12" → 12), or -1.
int64_t TrailingNumber(const std::string& name) {
  size_t start = name.size();
  while (start > 0 &&
         std::isdigit(static_cast<unsigned char>(name[start - 1]))) {
    --start;
  }
  if (start == name.size() || name.size() - start > 15) return -1;
  return std::stoll(name.substr(start));
}

// The names of a group's members, in natural order.
std::vector<std::string> Members(hid_t group) {
  std::vector<std::string> names;
  H5G_info_t info;
  if (H5Gget_info(group, &info) < 0) return names;
  for (hsize_t i = 0; i < info.nlinks; ++i) {
    const ssize_t size = H5Lget_name_by_idx(
        group, ".", H5_INDEX_NAME, H5_ITER_INC, i, nullptr, 0, H5P_DEFAULT);
    if (size < 0) continue;
    std::string name(static_cast<size_t>(size) + 1, '\0');
    H5Lget_name_by_idx(group, ".", H5_INDEX_NAME, H5_ITER_INC, i, name.data(),
                       name.size(), H5P_DEFAULT);
    name.resize(static_cast<size_t>(size));
    names.push_back(name);
  }
  std::sort(names.begin(), names.end(), NaturalLess);
  return names;
}

std::string List(const std::vector<std::string>& names) {
  if (names.empty()) return "nothing";
  std::string out;
  for (size_t i = 0; i < names.size() && i < 12; ++i) {
    out += (i > 0 ? ", " : "") + names[i];
  }
  if (names.size() > 12) out += ", …";
  return out;
}

// The HDF5 object type of `name` below `group` (H5I_GROUP, H5I_DATASET), or
// H5I_BADID when there is none.
H5I_type_t ObjectType(hid_t group, const std::string& name) {
  const Handle object(H5Oopen(group, name.c_str(), H5P_DEFAULT), H5Oclose);
  return object.ok() ? H5Iget_type(object.get()) : H5I_BADID;
}

class Hdf5File {
 public:
  explicit Hdf5File(const std::string& path)
      : path_(path),
        file_(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose) {
    if (!file_.ok()) {
      ThrowInputError(path,
                      "cannot be opened as an HDF5 file (damaged or "
                      "truncated?)");
    }
  }

  hid_t get() const { return file_.get(); }

  [[noreturn]] void Fail(const std::string& dataset,
                         const std::string& what) const {
    ThrowInputError(path_, "dataset '" + dataset + "' " + what);
  }

  // The full path of `name` in the group at `group_path`.
  static std::string FullName(const std::string& group_path,
                              const std::string& name) {
    if (!name.empty() && name.front() == '/') return name;
    return (group_path == "/" ? "" : group_path) + "/" + name;
  }

  // Reads a dataset of rank 1 (one value per sample), 2 (samples × values)
  // or, when `max_rank` allows, 3 (samples × D × D) as samples × values.
  // Floating-point values only, unless `integers` allows those too.
  RowMatrix Read(hid_t group, const std::string& group_path,
                 const std::string& name, int max_rank, bool integers) const {
    const std::string full = FullName(group_path, name);
    const H5I_type_t type = ObjectType(group, name);
    if (type == H5I_BADID) {
      // What the deepest group on the way holds.
      std::string parent = name;
      while (true) {
        const size_t slash = parent.rfind('/');
        parent = slash == std::string::npos ? "" : parent.substr(0, slash);
        if (parent.empty() || ObjectType(group, parent) == H5I_GROUP) break;
      }
      const bool absolute = !name.empty() && name.front() == '/';
      const std::string where = parent.empty() ? (absolute ? "/" : group_path)
                                               : FullName(group_path, parent);
      const Handle holder(
          H5Gopen2(group,
                   parent.empty() ? (absolute ? "/" : ".") : parent.c_str(),
                   H5P_DEFAULT),
          H5Gclose);
      Fail(full, "does not exist (" + where + " holds: " +
                     List(holder.ok() ? Members(holder.get())
                                      : std::vector<std::string>()) +
                     ")");
    }
    if (type != H5I_DATASET) {
      const Handle inner(H5Gopen2(group, name.c_str(), H5P_DEFAULT), H5Gclose);
      Fail(full, "is a group, not a dataset (it holds: " +
                     List(inner.ok() ? Members(inner.get())
                                     : std::vector<std::string>()) +
                     ")");
    }
    const Handle dataset(H5Dopen2(group, name.c_str(), H5P_DEFAULT), H5Dclose);
    if (!dataset.ok()) Fail(full, "cannot be opened");
    const Handle data_type(H5Dget_type(dataset.get()), H5Tclose);
    const H5T_class_t type_class = H5Tget_class(data_type.get());
    if (type_class != H5T_FLOAT && !(integers && type_class == H5T_INTEGER)) {
      const char* what = type_class == H5T_INTEGER  ? "integers"
                         : type_class == H5T_STRING ? "strings"
                         : type_class == H5T_COMPOUND
                             ? "compound records"
                             : "values that are not numbers";
      Fail(full, std::string("holds ") + what +
                     "; floating-point values are needed" +
                     (integers ? " (or integers)" : ""));
    }
    const Handle space(H5Dget_space(dataset.get()), H5Sclose);
    const int rank = H5Sget_simple_extent_ndims(space.get());
    if (rank < 1 || rank > max_rank) {
      Fail(full, "has rank " + std::to_string(std::max(rank, 0)) + "; " +
                     (max_rank == 3 ? "(samples), (samples × D·D) or "
                                      "(samples × D × D) is needed"
                                    : "(samples) or (samples × values) is "
                                      "needed"));
    }
    std::vector<hsize_t> dims(static_cast<size_t>(rank));
    H5Sget_simple_extent_dims(space.get(), dims.data(), nullptr);
    if (rank == 3 && dims[1] != dims[2]) {
      Fail(full, "has shape (" + std::to_string(dims[0]) + ", " +
                     std::to_string(dims[1]) + ", " + std::to_string(dims[2]) +
                     "); a projection needs (samples, D, D)");
    }
    hsize_t width = 1;
    for (int r = 1; r < rank; ++r) width *= dims[static_cast<size_t>(r)];
    const hsize_t rows = dims[0];
    // The same bound on values held as for CSV files (2 GiB of doubles).
    constexpr hsize_t kMaxValues = hsize_t{1} << 28;
    if (width == 0 || rows == 0) Fail(full, "is empty");
    if (width > kMaxValues || rows > kMaxValues / width) {
      Fail(full,
           "is too large: more than " + std::to_string(kMaxValues) + " values");
    }
    RowMatrix values(static_cast<int64_t>(rows), static_cast<int64_t>(width));
    if (H5Dread(dataset.get(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT,
                values.data()) < 0) {
      Fail(full, "cannot be read (damaged file?)");
    }
    for (int64_t i = 0; i < values.rows(); ++i) {
      for (int64_t j = 0; j < values.cols(); ++j) {
        if (!std::isfinite(values(i, j))) {
          Fail(full, "has a value that is not finite (NaN or inf) at sample " +
                         std::to_string(i) +
                         (values.cols() > 1 ? ", value " + std::to_string(j)
                                            : std::string()));
        }
      }
    }
    return values;
  }

 private:
  std::string path_;
  Handle file_;
};

// The datasets one quantity is read from ("" entries: none).
std::vector<std::string> DatasetNames(const VectorColumns& v,
                                      const char* fallback) {
  switch (v.kind) {
    case VectorColumns::Kind::kNames:
      return v.names;
    case VectorColumns::Kind::kPrefix:
      return {v.prefix};  // a single name: the dataset itself
    case VectorColumns::Kind::kDerivative:
      return {};
    case VectorColumns::Kind::kDefault:
      break;
  }
  return {fallback};
}

// One demonstration (or the flat file) read.
struct Part {
  std::string group;  // its path, for messages
  RowMatrix x, u, a, projection;
  RowMatrix t, traj, phi;  // one column each
};

}  // namespace

bool IsHdf5File(const std::string& path) {
  static const char kSignature[8] = {'\x89', 'H',  'D',    'F',
                                     '\r',   '\n', '\x1a', '\n'};
  // Only a regular file can be HDF5 (the library seeks). Opening anything
  // else to look would consume what a FIFO or a terminal delivers, and the
  // reader that opens it next would wait for input that never comes.
  struct stat info;
  if (stat(path.c_str(), &info) != 0 || !S_ISREG(info.st_mode)) return false;
  std::ifstream in(path, std::ios::binary);
  if (!in) return false;
  char head[8];
  for (std::streamoff at = 0; at <= (std::streamoff{1} << 20);
       at = at == 0 ? 512 : 2 * at) {
    in.seekg(at);
    if (!in.read(head, sizeof(head))) return false;
    if (std::memcmp(head, kSignature, sizeof(head)) == 0) return true;
  }
  return false;
}

Dataset ReadHdf5Dataset(const std::string& path, const ColumnMapping& mapping,
                        const DatasetRequirements& required) {
  const QuietHdf5 quiet;
  const Hdf5File file(path);
  // The demonstrations' groups, or the root as the one table.
  std::vector<std::string> groups;
  const bool demos = ObjectType(file.get(), mapping.demos) == H5I_GROUP;
  if (demos) {
    const Handle parent(
        H5Gopen2(file.get(), mapping.demos.c_str(), H5P_DEFAULT), H5Gclose);
    for (const std::string& name : Members(parent.get())) {
      if (ObjectType(parent.get(), name) == H5I_GROUP) {
        groups.push_back("/" + mapping.demos + "/" + name);
      }
    }
    if (groups.empty()) {
      ThrowInputError(path, "group '/" + mapping.demos +
                                "' holds no demonstration groups (demo_0, …)");
    }
    if (!mapping.traj.name.empty()) {
      ThrowInputError(mapping.traj.origin.path, mapping.traj.origin.line,
                      mapping.traj.origin.column,
                      "'" + mapping.traj.origin.key + "' is not used for " +
                          path +
                          ": each demonstration group is one trajectory");
    }
  } else if (mapping.demos != "data") {
    ThrowInputError(path, "has no group '/" + mapping.demos +
                              "' (columns.demos) of demonstrations");
  } else {
    groups.push_back("/");
  }

  const std::vector<std::string> x_names = DatasetNames(mapping.x, "x");
  const std::vector<std::string> u_names = DatasetNames(mapping.u, "u");
  const std::vector<std::string> a_names = DatasetNames(mapping.a, "a");
  const std::vector<std::string> n_names =
      DatasetNames(mapping.projection, "N");
  using Kind = VectorColumns::Kind;
  std::vector<Part> parts;
  int64_t total = 0;
  for (const std::string& group_path : groups) {
    const Handle group(H5Gopen2(file.get(), group_path.c_str(), H5P_DEFAULT),
                       H5Gclose);
    Part part;
    part.group = group_path;
    // Joins the datasets `names` column by column; optional defaults that
    // are absent give an empty matrix.
    auto read = [&](const std::vector<std::string>& names, bool optional,
                    int max_rank, bool integers) {
      RowMatrix joined;
      if (names.empty()) return joined;
      if (optional && ObjectType(group.get(), names[0]) == H5I_BADID) {
        return joined;
      }
      std::string first;
      for (const std::string& name : names) {
        RowMatrix m =
            file.Read(group.get(), group_path, name, max_rank, integers);
        if (joined.size() == 0) {
          joined = std::move(m);
          first = name;
          continue;
        }
        if (m.rows() != joined.rows()) {
          file.Fail(Hdf5File::FullName(group_path, name),
                    "has " + std::to_string(m.rows()) + " samples but '" +
                        Hdf5File::FullName(group_path, first) + "' has " +
                        std::to_string(joined.rows()));
        }
        RowMatrix both(joined.rows(), joined.cols() + m.cols());
        both << joined, m;
        joined = std::move(both);
      }
      return joined;
    };
    if (mapping.x.kind == Kind::kDefault &&
        ObjectType(group.get(), "x") == H5I_BADID) {
      ThrowInputError(path, "has no dataset 'x' in " + group_path +
                                " (it holds: " + List(Members(group.get())) +
                                "): name the state's datasets in the problem "
                                "file, e.g. columns: {x: obs/joint_pos, u: "
                                "actions}");
    }
    part.x = read(x_names, false, 2, false);
    part.u = read(u_names, mapping.u.kind == Kind::kDefault, 2, false);
    part.a = read(a_names, mapping.a.kind == Kind::kDefault, 2, false);
    part.projection =
        read(n_names, mapping.projection.kind == Kind::kDefault, 3, false);
    auto scalar = [&](const ScalarColumn& s, const char* fallback,
                      bool integers) {
      const std::vector<std::string> names = {s.name.empty() ? fallback
                                                             : s.name};
      RowMatrix m = read(names, s.name.empty(), 2, integers);
      if (m.cols() > 1) {
        file.Fail(Hdf5File::FullName(group_path, names[0]),
                  "has " + std::to_string(m.cols()) +
                      " values per sample; one is needed");
      }
      return m;
    };
    part.t = scalar(mapping.t, "t", false);
    if (!demos) part.traj = scalar(mapping.traj, "traj", true);
    part.phi = scalar(mapping.phi, "phi", false);
    // Every quantity has one row per sample of x.
    const std::pair<const RowMatrix*, std::string> quantities[] = {
        {&part.u, u_names.empty() ? "" : u_names[0]},
        {&part.a, a_names[0]},
        {&part.projection, n_names[0]},
        {&part.t, mapping.t.name.empty() ? "t" : mapping.t.name},
        {&part.traj, mapping.traj.name.empty() ? "traj" : mapping.traj.name},
        {&part.phi, mapping.phi.name.empty() ? "phi" : mapping.phi.name}};
    for (const auto& [m, name] : quantities) {
      if (m->size() > 0 && m->rows() != part.x.rows()) {
        file.Fail(Hdf5File::FullName(group_path, name),
                  "has " + std::to_string(m->rows()) + " samples but '" +
                      Hdf5File::FullName(group_path, x_names[0]) + "' has " +
                      std::to_string(part.x.rows()));
      }
    }
    total += part.x.rows();
    parts.push_back(std::move(part));
  }

  // The first demonstration fixes D and which quantities are present.
  const Part& first = parts.front();
  const int64_t dim = first.x.cols();
  auto name_of = [&](const Part& part, const std::vector<std::string>& names) {
    return Hdf5File::FullName(part.group, names.empty() ? "" : names[0]);
  };
  for (const Part& part : parts) {
    if (part.x.cols() != dim) {
      file.Fail(name_of(part, x_names), "has " + std::to_string(part.x.cols()) +
                                            " values per sample but '" +
                                            name_of(first, x_names) + "' has " +
                                            std::to_string(dim));
    }
    auto check = [&](const RowMatrix& m, const RowMatrix& in_first,
                     const std::vector<std::string>& names, int64_t width,
                     const char* what) {
      if ((m.size() > 0) != (in_first.size() > 0)) {
        file.Fail(name_of(in_first.size() > 0 ? part : first, names),
                  "is missing, but '" +
                      name_of(in_first.size() > 0 ? first : part, names) +
                      "' exists: every demonstration needs the same datasets");
      }
      if (m.size() > 0 && m.cols() != width) {
        file.Fail(name_of(part, names),
                  "has " + std::to_string(m.cols()) + " values per sample, " +
                      "but " + what + " needs " + std::to_string(width) +
                      " (D = " + std::to_string(dim) + " from '" +
                      name_of(first, x_names) + "')");
      }
    };
    check(part.u, first.u, u_names, dim, "the action u");
    check(part.a, first.a, a_names, dim, "the true policy a");
    check(part.projection, first.projection, n_names, dim * dim,
          "the projection N");
    check(part.t, first.t, {mapping.t.name.empty() ? "t" : mapping.t.name}, 1,
          "t");
    check(part.phi, first.phi,
          {mapping.phi.name.empty() ? "phi" : mapping.phi.name}, 1, "phi");
  }

  Dataset data;
  data.path = path;
  data.dim = static_cast<int>(dim);
  data.x.resize(total, dim);
  if (first.u.size() > 0) data.u.resize(total, dim);
  if (first.a.size() > 0) data.a.resize(total, dim);
  if (first.projection.size() > 0) data.projection.resize(total, dim * dim);
  data.t.resize(total);
  if (first.phi.size() > 0) data.phi.resize(total);
  // Demonstrations are numbered by their names' numbers when these are all
  // distinct, else by position.
  std::vector<int64_t> ids;
  if (demos) {
    std::set<int64_t> distinct;
    for (const std::string& group : groups) {
      const int64_t id = TrailingNumber(group.substr(group.rfind('/') + 1));
      if (id < 0 || !distinct.insert(id).second) {
        ids.clear();
        break;
      }
      ids.push_back(id);
    }
    if (ids.empty()) {
      for (size_t i = 0; i < groups.size(); ++i)
        ids.push_back(static_cast<int64_t>(i));
    }
  }
  if (demos || first.traj.size() > 0)
    data.traj.resize(static_cast<size_t>(total));
  const double dt = mapping.dt.value_or(1.0);
  if (mapping.dt && first.t.size() > 0) {
    ThrowInputError(
        mapping.dt_origin.path, mapping.dt_origin.line,
        mapping.dt_origin.column,
        "'" + mapping.dt_origin.key + "' is given, but " + path +
            " has times ('" +
            Hdf5File::FullName(first.group,
                               mapping.t.name.empty() ? "t" : mapping.t.name) +
            "'): use one of them");
  }
  int64_t at = 0;
  for (size_t p = 0; p < parts.size(); ++p) {
    const Part& part = parts[p];
    const int64_t n = part.x.rows();
    data.x.middleRows(at, n) = part.x;
    if (data.has_u()) data.u.middleRows(at, n) = part.u;
    if (data.has_a()) data.a.middleRows(at, n) = part.a;
    if (data.has_projection())
      data.projection.middleRows(at, n) = part.projection;
    if (data.has_phi()) data.phi.segment(at, n) = part.phi.col(0);
    for (int64_t i = 0; i < n; ++i) {
      data.t(at + i) =
          part.t.size() > 0 ? part.t(i, 0) : static_cast<double>(i) * dt;
      if (demos) {
        data.traj[static_cast<size_t>(at + i)] = ids[p];
      } else if (part.traj.size() > 0) {
        const double id = part.traj(i, 0);
        if (id != std::floor(id) || std::fabs(id) > 9e15) {
          file.Fail(Hdf5File::FullName(part.group, mapping.traj.name.empty()
                                                       ? "traj"
                                                       : mapping.traj.name),
                    "has a trajectory id that is not an integer at sample " +
                        std::to_string(i));
        }
        data.traj[static_cast<size_t>(at + i)] = static_cast<int64_t>(id);
      }
    }
    at += n;
  }
  if (required.u && !data.has_u()) {
    ThrowInputError(path,
                    "has no action dataset 'u': name it with columns.u "
                    "(u: actions, say) or estimate it with 'u: "
                    "derivative' (needed for training)");
  }
  if (required.projection && !data.has_projection()) {
    ThrowInputError(path,
                    "has no projection dataset 'N': name it with "
                    "columns.N (needed for 'projection: known')");
  }
  if (required.a && !data.has_a()) {
    ThrowInputError(path,
                    "has no true-policy dataset 'a' (needed to evaluate)");
  }
  if (required.traj && !data.has_traj()) {
    ThrowInputError(path,
                    "has no trajectories: no demonstration groups and no "
                    "'traj' dataset (needed for 'integrate')");
  }
  return data;
}

}  // namespace nullspace
