// The vehicle seam, checked for every registered type with nothing type-specific in the
// tests' bodies: the registration is consistent with the protocol, each type's state list
// covers its state, a World spawns, ticks and samples it, the samples record with the
// type's effectors, and the debrief names it as its registration says.
#include "shared/vehicle/registry.h"

#include <sstream>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "db/export/acmi_encoder.h"
#include "server/net/session_messages.h"
#include "server/net/session_records.h"
#include "server/range/session.h"
#include "tests/support/test_assets.h"
#include "shared/math/units.h"
#include "tests/support/test_world.h"

namespace sortie::vehicle {
namespace {

using ::testing::HasSubstr;

TEST(VehicleSeam, EveryTypeIsTheProtocolsTypeOfTheSameName) {
  ForEachVehicle([&]<class V>() {
    std::string upper(V::kInfo.name);
    for (char& c : upper) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
    EXPECT_EQ(v1::AircraftType_Name(static_cast<v1::AircraftType>(V::kInfo.wire_type)), "AIRCRAFT_TYPE_" + upper);
    EXPECT_EQ(FindVehicleByName(V::kInfo.name), kVehicleIndex<V>);
    EXPECT_EQ(FindVehicleByWireType(V::kInfo.wire_type), kVehicleIndex<V>);
    // Its collision mesh is in the range's library; its gun is there if it says so.
    const range::RangeAssets& assets = testing::TestAssets();
    EXPECT_TRUE(assets.FindMesh(V::kInfo.collision_mesh).has_value()) << V::kInfo.name;
    EXPECT_EQ(assets.Gun(kVehicleIndex<V>) != nullptr, V::kInfo.armed) << V::kInfo.name;
    for (std::string_view effector : V::kInfo.effectors) {
      // Names carry their unit ("_rad", "_ratio", ...): a suffix after an underscore.
      EXPECT_NE(effector.find('_'), std::string_view::npos) << effector;
      EXPECT_EQ(effector.find(','), std::string_view::npos) << effector;
    }
  });
  EXPECT_FALSE(FindVehicleByName("zeppelin").has_value());
  EXPECT_FALSE(FindVehicleByWireType(0).has_value());
}

TEST(VehicleSeam, EveryTypesStateListCoversItsState) {
  ForEachVehicle([&]<class V>() {
    typename V::State state{};
    std::size_t listed = 0, integrated = 0;
    V::VisitState(state, [&](std::string_view name, const auto& field, auto role) {
      EXPECT_FALSE(name.empty());
      listed += sizeof field;
      if (static_cast<int>(role) == 0) integrated += sizeof field;
    });
    EXPECT_EQ(listed, sizeof(typename V::State)) << V::kInfo.name << ": a field is missing from its list";
    EXPECT_GT(integrated, 0u) << V::kInfo.name;
  });
}

// A session with one aircraft of every registered type, flown hands-off for a second.
struct MixedSession {
  range::RangeSession session;
  std::vector<range::EntityId> ids;

  MixedSession()
      : session(1, Config(), *geodesy::RangeOrigin::Make(Config().origin), testing::TestAssets(),
                {&testing::FlatTerrain(10.0), nullptr}, testing::TestSpawn()) {
    ForEachVehicle([&]<class V>() {
      auto id = session.GetWorld().AddAircraft(std::string(V::kInfo.name) + "-1", kVehicleIndex<V>);
      EXPECT_TRUE(id.has_value()) << V::kInfo.name << ": " << (id ? "" : id.error().message);
      if (id) ids.push_back(*id);
    });
    session.Start();
    for (int i = 0; i < 1000; ++i) session.Advance();
  }
  static range::SessionConfig Config() {
    range::SessionConfig c;
    c.name = "mixed";
    c.origin = {22.99, 120.21, 10.0};
    return c;
  }
};

TEST(VehicleSeam, EveryTypeSpawnsTicksAndSamplesInOneWorld) {
  MixedSession mixed;
  const range::World& world = mixed.session.GetWorld();
  ASSERT_EQ(mixed.ids.size(), kVehicleTypeCount);
  for (range::EntityId id : mixed.ids) {
    const range::Aircraft* a = world.Find(id);
    ASSERT_NE(a, nullptr);
    EXPECT_EQ(a->crashes + a->faults, 0u) << InfoOf(a->type).name;
    const wire::EntitySample s = world.Sample(*a);
    EXPECT_EQ(s.effector_count, InfoOf(a->type).effectors.size());
    EXPECT_TRUE(s.position_ned_m.allFinite() && s.specific_force_body_mps2.allFinite());
    // A second of flight (or of standing on a runway) keeps the accelerometer near 1 g.
    EXPECT_NEAR(s.specific_force_body_mps2.norm(), units::kStandardGravityMps2, 0.2 * units::kStandardGravityMps2)
        << InfoOf(a->type).name;
    v1::EntityInfo info;
    server::DescribeAircraft(*a, range::kDefaultAircraftHealth, info);
    EXPECT_EQ(info.aircraft_type(), InfoOf(a->type).wire_type);
    EXPECT_EQ(info.effectors_size(), static_cast<int>(InfoOf(a->type).effectors.size()));
  }
}

TEST(VehicleSeam, EveryTypeRecordsAndExportsAsItsRegistrationSays) {
  MixedSession mixed;
  const std::vector<db::SampleRecord> samples = server::SampleRecordsOf(mixed.session);
  debrief::AcmiSource source;
  source.session = server::SessionRecordOf(mixed.session, "2026-12-17T10:00:00.000Z");
  for (const range::Aircraft& a : mixed.session.GetWorld().AircraftList())
    source.entities.push_back(server::AircraftRecordOf(mixed.session, a));
  std::ostringstream acmi;
  debrief::AcmiEncoder encoder(source, acmi);
  for (const db::SampleRecord& s : samples) encoder.Sample(s);
  const std::string text = acmi.str();
  for (const range::Aircraft& a : mixed.session.GetWorld().AircraftList()) {
    const VehicleInfo& info = InfoOf(a.type);
    const db::EntityRecord record = server::AircraftRecordOf(mixed.session, a);
    EXPECT_EQ(record.type, info.name);
    EXPECT_EQ(record.effectors.size(), info.effectors.size());
    // Its samples carry its effectors, and nothing beyond them.
    for (const db::SampleRecord& s : samples) {
      if (s.entity_id != a.id) continue;
      for (std::size_t i = 0; i < db::kMaxEffectors; ++i)
        EXPECT_EQ(std::isfinite(s.effectors[i]), i < info.effectors.size()) << info.name << " effector " << i;
    }
    EXPECT_THAT(text, HasSubstr(debrief::AcmiObjectId(a.id) + ",T="));
    EXPECT_THAT(text, HasSubstr(",Type=" + std::string(info.acmi_type) + ",Name=" + std::string(info.display_name)));
  }
}

}  // namespace
}  // namespace sortie::vehicle
