// Reading a TOML configuration's fields with errors that name the file and line:
// the server's configuration and a range's description (which stations read too) use
// the same rules. Header-only (toml++ is).
#pragma once

#include <algorithm>
#include <cstdint>
#include <expected>
#include <initializer_list>
#include <limits>
#include <string>
#include <string_view>
#include <type_traits>

#include <toml++/toml.h>

#include "shared/common/error.h"

namespace sortie::toml_fields {

// Reads `key` of `table` into `out` if present; fails if present with the wrong type.
template <class T>
std::expected<void, Error> Read(const toml::table& table, const std::string& file, const char* key, T& out) {
  const toml::node* node = table.get(key);
  if (!node) return {};
  if constexpr (std::is_same_v<T, std::string>) {
    if (auto v = node->value<std::string>()) {
      out = *v;
      return {};
    }
  } else if constexpr (std::is_floating_point_v<T>) {
    if (auto v = node->value<double>()) {
      out = *v;
      return {};
    }
  } else {
    if (auto v = node->value<std::int64_t>(); v && *v >= 0) {
      out = static_cast<T>(*v);
      return {};
    }
  }
  const auto& where = node->source().begin;
  return std::unexpected(Error{file + ":" + std::to_string(where.line) + ": key '" + key + "' has the wrong type"});
}

inline std::string Where(const std::string& file, const toml::node& node) {
  return file + ":" + std::to_string(node.source().begin.line);
}

// Fails naming the first key of `table` that is not in `known`.
inline std::expected<void, Error> CheckKeys(const toml::table& table, const std::string& file,
                                     const char* section,
                                     std::initializer_list<std::string_view> known) {
  for (auto&& [key, node] : table)
    if (std::find(known.begin(), known.end(), key.str()) == known.end())
      return std::unexpected(Error{Where(file, node) + ": unknown key '" + std::string(key.str()) +
                                   "' in " + section});
  return {};
}

// Reads a number that must be there.
inline std::expected<double, Error> Required(const toml::table& table, const std::string& file,
                                      const char* section, const char* key) {
  double value = std::numeric_limits<double>::quiet_NaN();
  if (auto r = Read(table, file, key, value); !r) return std::unexpected(r.error());
  if (!table.get(key)) {
    const auto& where = table.source().begin;
    return std::unexpected(
        Error{file + ":" + std::to_string(where.line) + ": " + section + " needs '" + key + "'"});
  }
  return value;
}

}  // namespace sortie::toml_fields
