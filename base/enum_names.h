// Name tables for enums written in files: one {value, name} table per enum
// gives ToString, FromString and the "'a', 'b' or 'c'" list of an error.
//
//   const EnumName<LossKind> kLosses[] = {{LossKind::kNone, "none"}, …};
//   const char* ToString(LossKind v) { return NameOf(kLosses, v); }
#ifndef NULLSPACE_BASE_ENUM_NAMES_H_
#define NULLSPACE_BASE_ENUM_NAMES_H_

#include <cstddef>
#include <string>

namespace nullspace::internal {

template <typename Enum>
struct EnumName {
  Enum value;
  const char* name;
};

// The name of `value`, "?" for a value not in the table.
template <typename Enum, size_t N>
const char* NameOf(const EnumName<Enum> (&table)[N], Enum value) {
  for (const auto& entry : table) {
    if (entry.value == value) return entry.name;
  }
  return "?";
}

// Sets *value and returns true when `name` is in the table.
template <typename Enum, size_t N>
bool ValueOf(const EnumName<Enum> (&table)[N], const std::string& name,
             Enum* value) {
  for (const auto& entry : table) {
    if (name == entry.name) {
      *value = entry.value;
      return true;
    }
  }
  return false;
}

// "'a', 'b' or 'c'".
template <typename Enum, size_t N>
std::string Choices(const EnumName<Enum> (&table)[N]) {
  std::string out;
  for (size_t i = 0; i < N; ++i) {
    if (i > 0) out += i + 1 == N ? " or " : ", ";
    out += std::string("'") + table[i].name + "'";
  }
  return out;
}

}  // namespace nullspace::internal

#endif  // NULLSPACE_BASE_ENUM_NAMES_H_
