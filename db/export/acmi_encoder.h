// A recorded session as Tacview ACMI 2.2 text: the header and global properties, then
// time frames of object transforms and properties, and events, written as the records
// arrive in tick order (SessionStore::Replay's order). It keeps one small state per
// object (what was last written, to write only what changed), never the session, so a
// session of any length encodes in constant memory; a live telemetry stream can use it
// the same way.
//
// The mapping (docs: db/README.md, "Debrief export"):
// - object ids: the entity id in lower-case hexadecimal; object 0 is the global object;
// - aircraft: Type and Name as the entity's record says (its vehicle type's Tacview
//   tags and name), Pilot and CallSign (the callsign), Coalition Allies, Color Blue;
//   every sample T= with six components (longitude | latitude | altitude | roll |
//   pitch | yaw, lon/lat relative to the integer ReferenceLongitude/ReferenceLatitude
//   nearest the range origin) and AOA, IAS (calibrated), TAS, Mach, Throttle,
//   VerticalGForce, plus Tacview's ratio properties for the effectors the type has of
//   them (kRatioEffectors: afterburner_ratio -> Afterburner, flaps_ratio -> Flaps, ...);
// - targets: Type and Name from the record (their mesh's), Coalition Enemies, Color Red;
// - a hit: `0,Event=Message|target|shooter|text` (ACMI has no hit event); destroyed:
//   `0,Event=Destroyed|target|text` then `-target`; removed: `0,Event=LeftArea|id|text`
//   then `-id`; the session's start, pause, resume and end: `0,Event=Bookmark|text`;
//   other events with an entity: Message. Rounds are not exported (fire and impact
//   events stay in the database).
// - values are written quantised (kDecimals) and only when the quantised value changed;
//   a T= field left empty means "unchanged", as the specification allows.
#pragma once

#include <cstdint>
#include <iterator>
#include <ostream>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "db/records.h"

namespace sortie::debrief {

// What the header and the objects' declarations need.
struct AcmiSource {
  db::SessionRecord session;
  std::vector<db::EntityRecord> entities;
  std::string data_source = "Sortie range server";
  std::string data_recorder = "sortie-ctl export";
  std::string author;  // the instructor, if known
};

// A text value as ACMI wants it: `,` as `\,`, `\` as `\\`, a line end as `\` then the
// line end; other control characters become spaces. (Event text also has `|` replaced
// by `/`: the specification gives no escape for it.)
std::string AcmiEscape(std::string_view text);
// An object id: lower-case hexadecimal without leading zeros.
std::string AcmiObjectId(std::uint64_t id);
// The calibrated airspeed (m/s) at true airspeed `tas_mps`, Mach `mach` and altitude
// `altitude_m` in the standard atmosphere: the pitot pressure (isentropic below Mach 1,
// Rayleigh's pitot formula above), read back as the sea-level speed that gives it
// (the subsonic inverse: exact below 340 m/s calibrated, which the range never exceeds).
double CalibratedAirspeed(double mach, double altitude_m);

// Effector names that Tacview shows as one of its 0..1 properties.
struct RatioEffector {
  std::string_view effector;  // as a vehicle type names it
  std::string_view property;  // Tacview's
};
inline constexpr RatioEffector kRatioEffectors[] = {
    {"afterburner_ratio", "Afterburner"},
    {"flaps_ratio", "Flaps"},
    {"landing_gear_ratio", "LandingGear"},
    {"airbrakes_ratio", "AirBrakes"},
};

class AcmiEncoder {
 public:
  // Decimal places of each written quantity, and so its quantisation.
  struct Decimals {
    static constexpr int kLonLat = 7;    // 1e-7 deg: about 1 cm
    static constexpr int kAltitude = 2;  // 1 cm
    static constexpr int kAngle = 2;     // 0.01 deg
    static constexpr int kSpeed = 1;     // 0.1 m/s
    static constexpr int kRatio = 3;     // Mach, throttle, afterburner
    static constexpr int kG = 2;         // 0.01 g
  };

  // Writes the file's header and global properties (the source is copied). `out` must
  // outlive the encoder.
  AcmiEncoder(const AcmiSource& source, std::ostream& out);

  // An entity that joined after the encoder was made (live telemetry).
  void AddEntity(const db::EntityRecord& entity) { entities_.insert_or_assign(entity.entity_id, entity); }

  // Records in tick order (events of a tick before its samples).
  void Event(const db::EventRecord& event);
  void Sample(const db::SampleRecord& sample);

  double ReferenceLatitude() const { return reference_latitude_deg_; }
  double ReferenceLongitude() const { return reference_longitude_deg_; }
  std::uint64_t ObjectsIntroduced() const { return introduced_; }

 private:
  // Aircraft properties written per sample, in this order (the ratio effectors, in
  // kRatioEffectors' order, between Throttle and VerticalGForce).
  static constexpr int kRatioCount = static_cast<int>(std::size(kRatioEffectors));
  enum Property { kAoa, kIas, kTas, kMach, kThrottle, kFirstRatio, kVerticalG = kFirstRatio + kRatioCount, kPropertyCount };
  struct Object {
    const db::EntityRecord* entity = nullptr;  // null: not in the entity table
    int ratio_effector[kRatioCount] = {};      // the effector index of each ratio property, -1 if none
    bool introduced = false, removed = false;
    long long transform[6] = {};  // quantised, as last written
    long long property[kPropertyCount] = {};
    bool property_written[kPropertyCount] = {};
  };

  // The records that follow are at `tick`; WriteLine starts its frame when needed.
  void FrameAt(db::Tick tick);
  void WriteLine(const std::string& line);
  // The object's id for an event, if it is in the file now (introduced, not removed).
  bool Live(std::uint32_t entity) const;
  void Remove(std::uint32_t entity, std::string_view event, const std::string& text);
  void Declare(std::uint32_t entity, Object& object);

  std::ostream& out_;
  std::unordered_map<std::uint32_t, db::EntityRecord> entities_;  // node-stable: objects point in
  std::unordered_map<std::uint32_t, Object> objects_;
  double reference_latitude_deg_ = 0.0, reference_longitude_deg_ = 0.0;
  bool any_frame_ = false;
  db::Tick frame_tick_ = 0, pending_tick_ = 0;
  std::uint64_t introduced_ = 0;
  std::string line_;  // scratch
};

}  // namespace sortie::debrief
