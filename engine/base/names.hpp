// Names of enumeration values, one table per enumeration, for printing and for parsing model
// files, command lines and summaries: the table is the only list of the names.
#pragma once

#include <array>
#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include "engine/base/errors.hpp"

namespace ancf {

template <class E>
struct Named {
  E value;
  std::string_view name;
};

// "a, b, c".
std::string JoinNames(const std::vector<std::string_view>& names);

// The name of value ("?" if the table lacks it).
template <class E, std::size_t N>
constexpr std::string_view NameOf(const std::array<Named<E>, N>& table, E value) {
  for (const Named<E>& entry : table) {
    if (entry.value == value) return entry.name;
  }
  return "?";
}

// Every name, in table order.
template <class E, std::size_t N>
std::vector<std::string_view> NamesOf(const std::array<Named<E>, N>& table) {
  std::vector<std::string_view> names;
  for (const Named<E>& entry : table) names.push_back(entry.name);
  return names;
}

// The value named text; throws InvalidParameter(key, "<key> = '<text>': must be one of <names>").
template <class E, std::size_t N>
E ValueNamed(const std::array<Named<E>, N>& table, std::string_view text, std::string_view key) {
  for (const Named<E>& entry : table) {
    if (entry.name == text) return entry.value;
  }
  std::string message(key);
  message += " = '";
  message += text;
  message += "': must be one of ";
  message += JoinNames(NamesOf(table));
  throw InvalidParameter(std::string(key), message);
}

}  // namespace ancf
