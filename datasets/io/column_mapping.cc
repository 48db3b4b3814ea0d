#include "datasets/io/column_mapping.h"

#include <map>
#include <set>

#include <nullspace/base/error.h>

namespace nullspace {
namespace {

// The quantity a default column name belongs to, by the interface's grammar
// (as DatasetFromCsv reads it): 'x', 'u', 'a' (letter and a digit), 'N'
// (N, digit, at least 4 characters: N1_1), 't', 'j' (traj), 'p' (phi),
// 'c' (constraint), 'v' (v1: raw data's true component) and 'J' (J1_1: task
// Jacobians); 0 for names the data set does not use.
char DefaultQuantity(const std::string& name) {
  if (name == "t") return 't';
  if (name == "traj") return 'j';
  if (name == "phi") return 'p';
  if (name == "constraint") return 'c';  // projection: robot
  if (name.size() >= 2 &&
      (name[0] == 'x' || name[0] == 'u' || name[0] == 'a' || name[0] == 'v') &&
      name[1] >= '0' && name[1] <= '9') {
    return name[0];
  }
  if (name.size() >= 4 && (name[0] == 'N' || name[0] == 'J') &&
      name[1] >= '0' && name[1] <= '9') {
    return name[0];
  }
  return 0;
}

// A positive decimal index without leading zeros ("12"); 0 otherwise.
int PositiveIndex(const std::string& text) {
  if (text.empty() || text[0] == '0' || text.size() > 6) return 0;
  int value = 0;
  for (const char c : text) {
    if (c < '0' || c > '9') return 0;
    value = value * 10 + (c - '0');
  }
  return value;
}

[[noreturn]] void Fail(const MappingOrigin& origin, const std::string& what) {
  ThrowInputError(origin.path, origin.line, origin.column,
                  "'" + origin.key + "' " + what);
}

// A few of the header's names, for messages.
std::string SomeNames(const std::vector<std::string>& columns) {
  std::string out;
  for (size_t i = 0; i < columns.size() && i < 12; ++i) {
    out += (i > 0 ? ", " : "") + (columns[i].empty() ? "''" : columns[i]);
  }
  if (columns.size() > 12) out += ", …";
  return out;
}

class HeaderMapper {
 public:
  HeaderMapper(const std::vector<std::string>& columns,
               const std::string& data_path)
      : columns_(columns), data_path_(data_path) {
    for (size_t c = 0; c < columns.size(); ++c) {
      if (!columns[c].empty()) index_[columns[c]] = static_cast<int>(c);
    }
  }

  int Find(const std::string& name, const MappingOrigin& origin) const {
    const auto it = index_.find(name);
    if (it == index_.end()) {
      Fail(origin, "names column '" + name + "', which " + data_path_ +
                       " does not have (its columns: " + SomeNames(columns_) +
                       ")");
    }
    return it->second;
  }

  // Columns prefix1…prefixD in order; D is the largest index present.
  std::vector<int> Prefixed(const std::string& prefix,
                            const MappingOrigin& origin) const {
    std::map<int, int> found;
    for (size_t c = 0; c < columns_.size(); ++c) {
      const std::string& name = columns_[c];
      if (name.size() > prefix.size() &&
          name.compare(0, prefix.size(), prefix) == 0) {
        const int i = PositiveIndex(name.substr(prefix.size()));
        if (i > 0) found[i] = static_cast<int>(c);
      }
    }
    if (found.empty()) {
      Fail(origin, "is the prefix '" + prefix + "', but " + data_path_ +
                       " has no columns " + prefix + "1, " + prefix +
                       "2, … (its columns: " + SomeNames(columns_) + ")");
    }
    std::vector<int> order;
    for (int i = 1; i <= found.rbegin()->first; ++i) {
      const auto it = found.find(i);
      if (it == found.end()) {
        Fail(origin, "is the prefix '" + prefix + "': " + data_path_ + " has " +
                         prefix + std::to_string(found.rbegin()->first) +
                         " but no " + prefix + std::to_string(i));
      }
      order.push_back(it->second);
    }
    return order;
  }

  // Columns prefix{r}_{c}, row-major, for r, c = 1…dim.
  std::vector<int> PrefixedMatrix(const std::string& prefix, int dim,
                                  const MappingOrigin& origin) const {
    std::vector<int> order;
    for (int r = 1; r <= dim; ++r) {
      for (int c = 1; c <= dim; ++c) {
        const std::string name =
            prefix + std::to_string(r) + "_" + std::to_string(c);
        const auto it = index_.find(name);
        if (it == index_.end()) {
          Fail(origin, "is the prefix '" + prefix + "', but " + data_path_ +
                           " has no column '" + name + "' (" + prefix + "1_1…" +
                           prefix + std::to_string(dim) + "_" +
                           std::to_string(dim) +
                           " are needed for D = " + std::to_string(dim) + ")");
        }
        order.push_back(it->second);
      }
    }
    return order;
  }

 private:
  const std::vector<std::string>& columns_;
  const std::string& data_path_;
  std::map<std::string, int> index_;
};

}  // namespace

bool ColumnMapping::is_default() const {
  using Kind = VectorColumns::Kind;
  return x.kind == Kind::kDefault && u.kind == Kind::kDefault &&
         a.kind == Kind::kDefault && projection.kind == Kind::kDefault &&
         t.name.empty() && traj.name.empty() && phi.name.empty() &&
         smooth == 1 && !dt && demos == "data";
}

MappedHeader MapCsvHeader(const std::vector<std::string>& columns,
                          const ColumnMapping& mapping,
                          const std::string& data_path) {
  using Kind = VectorColumns::Kind;
  const HeaderMapper header(columns, data_path);
  // Quantities whose default names are replaced by the mapping.
  std::set<char> replaced;
  // Target name of every column named by the mapping.
  std::map<int, std::string> renamed;
  std::map<int, std::string> named_by;  // the key that named it
  auto assign = [&](int column, const std::string& name,
                    const MappingOrigin& origin) {
    const auto [it, fresh] = named_by.emplace(column, origin.key);
    if (!fresh) {
      Fail(origin, "names column '" + columns[static_cast<size_t>(column)] +
                       "', which '" + it->second + "' names too");
    }
    renamed[column] = name;
  };
  auto vector_columns = [&](const VectorColumns& v) -> std::vector<int> {
    std::vector<int> order;
    if (v.kind == Kind::kNames) {
      for (const std::string& name : v.names) {
        order.push_back(header.Find(name, v.origin));
      }
    } else if (v.kind == Kind::kPrefix) {
      order = header.Prefixed(v.prefix, v.origin);
    }
    return order;
  };

  int dim = 0;
  if (mapping.x.kind != Kind::kDefault) {
    const std::vector<int> order = vector_columns(mapping.x);
    dim = static_cast<int>(order.size());
    replaced.insert('x');
    for (int i = 0; i < dim; ++i) {
      assign(order[i], "x" + std::to_string(i + 1), mapping.x.origin);
    }
  } else {
    // D of the default x columns, for the lengths of mapped u, a and N.
    for (const std::string& name : columns) {
      if (DefaultQuantity(name) == 'x') {
        dim = std::max(dim, PositiveIndex(name.substr(1)));
      }
    }
  }
  auto map_vector = [&](const VectorColumns& v, char quantity) {
    if (v.kind == Kind::kDefault) return;
    replaced.insert(quantity);
    if (v.kind == Kind::kDerivative) return;
    const bool matrix = quantity == 'N';
    std::vector<int> order;
    if (matrix && v.kind == Kind::kPrefix) {
      order = header.PrefixedMatrix(v.prefix, dim, v.origin);
    } else {
      order = vector_columns(v);
    }
    const size_t wanted =
        matrix ? static_cast<size_t>(dim) * dim : static_cast<size_t>(dim);
    if (order.size() != wanted) {
      Fail(v.origin,
           "names " + std::to_string(order.size()) +
               " columns, but the state x has D = " + std::to_string(dim) +
               (matrix ? " (N needs D·D, row-major)" : ""));
    }
    for (size_t i = 0; i < order.size(); ++i) {
      const std::string name =
          matrix ? "N" + std::to_string(i / dim + 1) + "_" +
                       std::to_string(i % dim + 1)
                 : std::string(1, quantity) + std::to_string(i + 1);
      assign(order[i], name, v.origin);
    }
  };
  map_vector(mapping.u, 'u');
  map_vector(mapping.a, 'a');
  map_vector(mapping.projection, 'N');
  auto map_scalar = [&](const ScalarColumn& s, char quantity,
                        const std::string& name) {
    if (s.name.empty()) return;
    replaced.insert(quantity);
    assign(header.Find(s.name, s.origin), name, s.origin);
  };
  map_scalar(mapping.t, 't', "t");
  map_scalar(mapping.traj, 'j', "traj");
  map_scalar(mapping.phi, 'p', "phi");

  MappedHeader out;
  out.columns.resize(columns.size());
  out.skip.resize(columns.size());
  for (size_t c = 0; c < columns.size(); ++c) {
    const auto it = renamed.find(static_cast<int>(c));
    std::string name;
    if (it != renamed.end()) {
      name = it->second;
    } else if (const char q = DefaultQuantity(columns[c]);
               q != 0 && replaced.count(q) == 0) {
      name = columns[c];
    }
    out.skip[c] = name.empty();
    out.columns[c] = std::move(name);
  }
  return out;
}

}  // namespace nullspace
