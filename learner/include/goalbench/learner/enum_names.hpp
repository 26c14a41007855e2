// Enums with names: an enum E names its values once, and name_of / enum_from_name are the only
// conversions between the two (the option tables of options.hpp read and write enums by name).
#pragma once

#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace goalbench::learner {

// An enum E names its values with `std::span<const EnumName<E>> enum_names(E)` beside it (found by
// argument-dependent lookup); name_of and enum_from_name are the only conversions.
template <typename E>
struct EnumName {
  E value;
  std::string_view name;
};

template <typename E>
std::string_view name_of(E value) {
  for (const EnumName<E>& n : enum_names(E{}))
    if (n.value == value) return n.name;
  throw std::invalid_argument("an enum value without a name");
}

template <typename E>
std::optional<E> enum_from_name(std::string_view name) {
  for (const EnumName<E>& n : enum_names(E{}))
    if (n.name == name) return n.value;
  return std::nullopt;
}

template <typename E>
std::vector<std::string> enum_name_list() {
  std::vector<std::string> names;
  for (const EnumName<E>& n : enum_names(E{})) names.emplace_back(n.name);
  return names;
}

// "a", "a or b", "a, b or c".
std::string join_choices(const std::vector<std::string>& choices);

}  // namespace goalbench::learner
