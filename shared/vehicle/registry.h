// The registration table: the closed set of vehicle types the range flies, and the
// generic ways to reach them. Adding a type is one line in `RegisteredVehicles` (and
// its include); everything above the seam iterates this list or looks a type up by
// its index, name or wire value. Compile-time data and pure functions; any thread.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <optional>
#include <span>
#include <string_view>
#include <tuple>
#include <utility>
#include <variant>

#include "shared/vehicle/c172/c172_vehicle.h"
#include "shared/vehicle/f16/f16_vehicle.h"
#include "shared/vehicle/vehicle.h"

namespace sortie::vehicle {

template <Vehicle... V>
struct VehicleList {
  static constexpr std::size_t kCount = sizeof...(V);
  using Tuple = std::tuple<V...>;
};

// The registration table. The first type is the range's default (a join that names no
// type gets it).
using RegisteredVehicles = VehicleList<F16Vehicle, C172Vehicle>;

inline constexpr std::size_t kVehicleTypeCount = RegisteredVehicles::kCount;

// A type's position in the table: what the World and the records carry.
using VehicleTypeIndex = std::uint8_t;

template <std::size_t I>
using VehicleAt = std::tuple_element_t<I, RegisteredVehicles::Tuple>;

namespace detail {
template <class V, std::size_t I = 0>
constexpr VehicleTypeIndex IndexOf() {
  static_assert(I < kVehicleTypeCount, "not a registered vehicle type");
  if constexpr (std::is_same_v<V, VehicleAt<I>>)
    return static_cast<VehicleTypeIndex>(I);
  else
    return IndexOf<V, I + 1>();
}
template <std::size_t... I>
constexpr std::array<VehicleInfo, kVehicleTypeCount> Infos(std::index_sequence<I...>) {
  return {VehicleAt<I>::kInfo...};
}
}  // namespace detail

template <class V>
inline constexpr VehicleTypeIndex kVehicleIndex = detail::IndexOf<V>();

inline constexpr std::array<VehicleInfo, kVehicleTypeCount> kVehicleInfos =
    detail::Infos(std::make_index_sequence<kVehicleTypeCount>{});

inline const VehicleInfo& InfoOf(VehicleTypeIndex type) { return kVehicleInfos[type]; }

// Checked once, here, for every registered type: unique names and wire values, a
// non-zero wire value, no more effectors than a snapshot carries.
consteval bool RegistrationIsConsistent() {
  for (std::size_t i = 0; i < kVehicleTypeCount; ++i) {
    const VehicleInfo& a = kVehicleInfos[i];
    if (a.wire_type <= 0 || a.name.empty() || a.effectors.size() > kMaxEffectors) return false;
    if (a.cruise_airspeed_mps <= 0.0 || a.max_airspeed_mps < a.cruise_airspeed_mps) return false;
    for (std::size_t j = i + 1; j < kVehicleTypeCount; ++j)
      if (kVehicleInfos[j].name == a.name || kVehicleInfos[j].wire_type == a.wire_type) return false;
  }
  return true;
}
static_assert(RegistrationIsConsistent(), "vehicle registration: names and wire types must be unique and set");

inline std::optional<VehicleTypeIndex> FindVehicleByName(std::string_view name) {
  for (std::size_t i = 0; i < kVehicleTypeCount; ++i)
    if (kVehicleInfos[i].name == name) return static_cast<VehicleTypeIndex>(i);
  return std::nullopt;
}

inline std::optional<VehicleTypeIndex> FindVehicleByWireType(int wire_type) {
  for (std::size_t i = 0; i < kVehicleTypeCount; ++i)
    if (kVehicleInfos[i].wire_type == wire_type) return static_cast<VehicleTypeIndex>(i);
  return std::nullopt;
}

// "f16, c172": for error messages and help texts.
inline std::string VehicleNames() {
  std::string out;
  for (const VehicleInfo& info : kVehicleInfos) out += (out.empty() ? "" : ", ") + std::string(info.name);
  return out;
}

// Calls f.template operator()<V>() for every registered type, in table order.
template <class F>
void ForEachVehicle(F&& f) {
  [&]<std::size_t... I>(std::index_sequence<I...>) {
    (f.template operator()<VehicleAt<I>>(), ...);
  }(std::make_index_sequence<kVehicleTypeCount>{});
}

namespace detail {
template <std::size_t I, class F>
decltype(auto) WithVehicleFrom(VehicleTypeIndex type, F& f) {
  if constexpr (I + 1 == kVehicleTypeCount) {
    return f.template operator()<VehicleAt<I>>();
  } else {
    if (type == I) return f.template operator()<VehicleAt<I>>();
    return WithVehicleFrom<I + 1>(type, f);
  }
}
}  // namespace detail

// Calls f.template operator()<V>() for the type at `type` and returns its result: for
// per-vehicle work outside a type's tick loop (a command, one sample). Pre: type <
// kVehicleTypeCount.
template <class F>
decltype(auto) WithVehicle(VehicleTypeIndex type, F&& f) {
  return detail::WithVehicleFrom<0>(type, f);
}

namespace detail {
template <template <class> class T, class... V>
std::tuple<T<V>...> PerVehicleTuple(VehicleList<V...>);
template <template <class> class T, class... V>
std::variant<T<V>...> AnyVehicleVariant(VehicleList<V...>);
}  // namespace detail

// One T<V> for every registered type V, in table order (e.g. each type's state array).
template <template <class> class T>
using PerVehicle = decltype(detail::PerVehicleTuple<T>(RegisteredVehicles{}));

template <class V, class Tuple>
decltype(auto) Get(Tuple&& per_vehicle) {
  return std::get<kVehicleIndex<V>>(std::forward<Tuple>(per_vehicle));
}

// A T<V> of any one registered type: what travels between threads for one vehicle (a
// trim computed on a worker, for instance). The variant's index is the type's index.
template <template <class> class T>
using AnyVehicle = decltype(detail::AnyVehicleVariant<T>(RegisteredVehicles{}));

template <class V>
using StateOf = typename V::State;
template <class V>
using TrimmedOf = Trimmed<typename V::State>;
template <class V>
using TrimResultOf = std::expected<Trimmed<typename V::State>, Error>;

// A trimmed state of any type, with the type it is.
using AnyTrimmed = AnyVehicle<TrimmedOf>;

// One model per registered type, loaded once at start and immutable after.
class VehicleModels;

// Trims a vehicle of the type at `type`; the result knows its type.
std::expected<AnyTrimmed, Error> TrimAny(const VehicleModels& models, VehicleTypeIndex type,
                                         const TrimRequest& request, const environment::Terrain& terrain);

class VehicleModels {
 public:
  // Every type's model from the data compiled in; fails naming the type.
  static std::expected<VehicleModels, Error> Load() {
    VehicleModels models;
    std::optional<Error> error;
    ForEachVehicle([&]<class V>() {
      if (error) return;
      auto model = V::LoadModel();
      if (!model) {
        error = model.error().WithContext(std::string(V::kInfo.name) + " model");
        return;
      }
      std::get<kVehicleIndex<V>>(models.models_) = std::make_unique<const typename V::Model>(std::move(*model));
    });
    if (error) return std::unexpected(*error);
    return models;
  }

  template <class V>
  const typename V::Model& Get() const {
    return *std::get<kVehicleIndex<V>>(models_);
  }

 private:
  template <class... V>
  static std::tuple<std::unique_ptr<const typename V::Model>...> TupleOf(VehicleList<V...>);
  decltype(TupleOf(RegisteredVehicles{})) models_;
};

inline std::expected<AnyTrimmed, Error> TrimAny(const VehicleModels& models, VehicleTypeIndex type,
                                                const TrimRequest& request, const environment::Terrain& terrain) {
  return WithVehicle(type, [&]<class V>() -> std::expected<AnyTrimmed, Error> {
    auto trim = V::Trim(models.Get<V>(), request, terrain);
    if (!trim) return std::unexpected(trim.error());
    return AnyTrimmed(std::in_place_index<kVehicleIndex<V>>, std::move(*trim));
  });
}

}  // namespace sortie::vehicle
