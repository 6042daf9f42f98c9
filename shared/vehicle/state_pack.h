// A vehicle's whole state as a flat list of doubles, in the order its VisitState lists
// the fields, and back: what the server sends a trainee of its own aircraft so that
// the station can run the same model from exactly the server's state (prediction).
// Doubles hold every field exactly: vectors and quaternions component by component,
// integer fields (flags, counters) as integers below 2^53. Pure functions; any thread.
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <expected>
#include <limits>
#include <span>
#include <string>
#include <type_traits>
#include <vector>

#include "shared/common/error.h"
#include "shared/math/types.h"

namespace sortie::vehicle {

namespace detail {

template <class T>
constexpr std::size_t PackedSize() {
  if constexpr (std::is_same_v<T, math::Vec3>)
    return 3;
  else if constexpr (std::is_same_v<T, math::Quat>)
    return 4;
  else if constexpr (std::is_arithmetic_v<T>)
    return 1;
  else
    static_assert(sizeof(T) == 0, "a state field of a type state_pack.h does not know");
}

// Integers beyond 2^53 would not survive the double.
inline constexpr double kLargestExactInteger = 9007199254740992.0;

}  // namespace detail

// How many doubles V's state packs into.
template <class V>
std::size_t PackedStateSize() {
  std::size_t n = 0;
  const typename V::State state{};
  V::VisitState(state, [&](auto, const auto& field, auto) {
    n += detail::PackedSize<std::remove_cvref_t<decltype(field)>>();
  });
  return n;
}

// Appends V's state to `out` (cleared first).
template <class V>
void PackState(const typename V::State& state, std::vector<double>& out) {
  out.clear();
  V::VisitState(state, [&](auto, const auto& field, auto) {
    using T = std::remove_cvref_t<decltype(field)>;
    if constexpr (std::is_same_v<T, math::Vec3>) {
      out.insert(out.end(), {field.x(), field.y(), field.z()});
    } else if constexpr (std::is_same_v<T, math::Quat>) {
      out.insert(out.end(), {field.w(), field.x(), field.y(), field.z()});
    } else {
      out.push_back(static_cast<double>(field));
    }
  });
}

// Reads V's state from `packed`. Fails, naming the field, when the count is not V's,
// a value is not finite, or an integer field's value is not an integer of its range.
template <class V>
std::expected<typename V::State, Error> UnpackState(std::span<const double> packed) {
  typename V::State state{};
  if (packed.size() != PackedStateSize<V>())
    return std::unexpected(Error{"state has " + std::to_string(packed.size()) + " values, the type has " +
                                 std::to_string(PackedStateSize<V>())});
  std::size_t at = 0;
  std::string bad;
  V::VisitState(state, [&](std::string_view name, auto& field, auto) {
    using T = std::remove_cvref_t<decltype(field)>;
    const double* v = packed.data() + at;
    at += detail::PackedSize<T>();
    for (std::size_t i = 0; i < detail::PackedSize<T>(); ++i)
      if (!std::isfinite(v[i]) && bad.empty()) bad = std::string(name) + " is not finite";
    if constexpr (std::is_same_v<T, math::Vec3>) {
      field = math::Vec3(v[0], v[1], v[2]);
    } else if constexpr (std::is_same_v<T, math::Quat>) {
      field = math::Quat(v[0], v[1], v[2], v[3]);
    } else if constexpr (std::is_floating_point_v<T>) {
      field = static_cast<T>(v[0]);
    } else {
      const bool integral = std::isfinite(v[0]) && v[0] == std::floor(v[0]) && v[0] >= 0.0 &&
                            v[0] <= detail::kLargestExactInteger &&
                            v[0] <= static_cast<double>(std::numeric_limits<T>::max());
      if (!integral && bad.empty()) bad = std::string(name) + " is not an integer of its range";
      if (integral) field = static_cast<T>(v[0]);
    }
  });
  if (!bad.empty()) return std::unexpected(Error{"state." + bad});
  return state;
}

}  // namespace sortie::vehicle
