#include "db/export/acmi_encoder.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "shared/atmosphere/us_standard_1976.h"

namespace sortie::debrief {
namespace {

constexpr double kDegreesPerRadian = 180.0 / std::numbers::pi;

long long Quantise(double value, int decimals) {
  static constexpr double kScale[] = {1.0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8};
  return std::llround(value * kScale[decimals]);
}

// A quantised value as decimal text, trailing zeros dropped: exact, no binary rounding.
void AppendFixed(std::string& out, long long q, int decimals) {
  if (q < 0) {
    out += '-';
    q = -q;
  }
  long long unit = 1;
  for (int i = 0; i < decimals; ++i) unit *= 10;
  out += std::to_string(q / unit);
  long long fraction = q % unit;
  if (fraction == 0) return;
  int digits = decimals;
  while (fraction % 10 == 0) {
    fraction /= 10;
    --digits;
  }
  const std::string text = std::to_string(fraction);
  out += '.';
  out.append(static_cast<std::size_t>(digits) - text.size(), '0');
  out += text;
}

// How an entity is called and tagged in Tacview: what its record says, else what its
// kind suggests (a record from before the debrief knew).
struct Looks {
  std::string type;
  std::string name;
};
Looks LooksOf(const db::EntityRecord& e) {
  const bool target = e.kind == "target";
  Looks looks{e.acmi_type, e.display_name};
  if (looks.type.empty()) looks.type = target ? "Ground+Static+Building" : "Air+FixedWing";
  if (looks.name.empty()) looks.name = target ? "Target" : e.type.empty() ? "Aircraft" : e.type;
  return looks;
}

bool IsTarget(const db::EntityRecord* e) { return e != nullptr && e->kind == "target"; }

// Event text: also no `|`, which would start another field.
std::string EventText(std::string_view text) {
  std::string t = AcmiEscape(text);
  for (char& c : t)
    if (c == '|') c = '/';
  return t;
}

}  // namespace

std::string AcmiEscape(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (c == ',' || c == '\\') {
      out += '\\';
      out += c;
    } else if (c == '\r' && i + 1 < text.size() && text[i + 1] == '\n') {
      continue;  // CRLF: one line end
    } else if (c == '\n' || c == '\r') {
      out += "\\\n";
    } else if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) {
      out += ' ';
    } else {
      out += c;
    }
  }
  return out;
}

std::string AcmiObjectId(std::uint64_t id) {
  static constexpr char kHex[] = "0123456789abcdef";
  if (id == 0) return "0";
  std::string out;
  for (; id != 0; id >>= 4) out.insert(out.begin(), kHex[id & 0xf]);
  return out;
}

double CalibratedAirspeed(double mach, double altitude_m) {
  // Sea level once: this runs for every aircraft sample of an export.
  static const atmosphere::AirData sea = atmosphere::UsStandard1976(0.0, 0.0);
  const atmosphere::AirData air = atmosphere::UsStandard1976(altitude_m, 0.0);
  const double m2 = mach * mach;
  const double pitot_over_static =
      mach <= 1.0 ? std::pow(1.0 + 0.2 * m2, 3.5) : 166.9215801 * std::pow(mach, 7.0) / std::pow(7.0 * m2 - 1.0, 2.5);
  const double impact_pa = air.static_pressure_pa * (pitot_over_static - 1.0);
  return sea.speed_of_sound_mps * std::sqrt(5.0 * (std::pow(impact_pa / sea.static_pressure_pa + 1.0, 2.0 / 7.0) - 1.0));
}

AcmiEncoder::AcmiEncoder(const AcmiSource& source, std::ostream& out) : out_(out) {
  for (const db::EntityRecord& e : source.entities) entities_.emplace(e.entity_id, e);
  const db::SessionRecord& s = source.session;
  reference_latitude_deg_ = std::round(s.origin_latitude_deg);
  reference_longitude_deg_ = std::round(s.origin_longitude_deg);
  const std::string& start = s.started_utc.empty() ? s.created_utc : s.started_utc;
  // The UTF-8 byte-order mark Tacview's own files start with, then the two fixed lines
  // and one global property per line.
  out_ << "\xEF\xBB\xBF" << "FileType=text/acmi/tacview\nFileVersion=2.2\n";
  out_ << "0,ReferenceTime=" << start << "\n";
  out_ << "0,RecordingTime=" << s.created_utc << "\n";
  line_.clear();
  AppendFixed(line_, Quantise(reference_longitude_deg_, 0), 0);
  out_ << "0,ReferenceLongitude=" << line_ << "\n";
  line_.clear();
  AppendFixed(line_, Quantise(reference_latitude_deg_, 0), 0);
  out_ << "0,ReferenceLatitude=" << line_ << "\n";
  out_ << "0,Title=" << AcmiEscape(s.name) << "\n";
  out_ << "0,DataSource=" << AcmiEscape(source.data_source) << "\n";
  out_ << "0,DataRecorder=" << AcmiEscape(source.data_recorder) << "\n";
  if (!source.author.empty()) out_ << "0,Author=" << AcmiEscape(source.author) << "\n";
  out_ << "0,Category=Gunnery training\n";
  out_ << "0,Comments=" << AcmiEscape("Sortie session " + std::to_string(s.id) + " (" + db::ToString(s.state) + ")")
       << "\n";
}

void AcmiEncoder::FrameAt(db::Tick tick) {
  // Ticks only grow (the records come in tick order): frames never go back.
  pending_tick_ = std::max(tick, pending_tick_);
}

void AcmiEncoder::WriteLine(const std::string& line) {
  // A frame's time line only once it has something in it.
  if (!any_frame_ || pending_tick_ != frame_tick_) {
    any_frame_ = true;
    frame_tick_ = pending_tick_;
    std::string frame = "#";
    AppendFixed(frame, static_cast<long long>(frame_tick_), 3);  // 1 tick = 1 ms
    out_ << frame << "\n";
  }
  out_ << line << "\n";
}

bool AcmiEncoder::Live(std::uint32_t entity) const {
  const auto it = objects_.find(entity);
  return it != objects_.end() && it->second.introduced && !it->second.removed;
}

void AcmiEncoder::Remove(std::uint32_t entity, std::string_view event, const std::string& text) {
  Object& o = objects_[entity];
  WriteLine("0,Event=" + std::string(event) + "|" + AcmiObjectId(entity) + "|" + EventText(text));
  WriteLine("-" + AcmiObjectId(entity));
  o.removed = true;
}

void AcmiEncoder::Event(const db::EventRecord& e) {
  const std::string& type = e.type;
  // Rounds are left out; so is a round's explosion and the per-burst ammunition note.
  if (type == "round_fired" || type == "round_impact" || type == "explosion" || type == "snapshot_rate") return;
  FrameAt(e.tick);
  const bool entity_live = e.entity_id != 0 && Live(e.entity_id);
  if (type == "destroyed" && entity_live) return Remove(e.entity_id, "Destroyed", e.text);
  if (type == "removed" && entity_live) return Remove(e.entity_id, "LeftArea", e.text);
  if (type.starts_with("session_")) {
    WriteLine("0,Event=Bookmark|" + EventText(e.text.empty() ? type : e.text));
    return;
  }
  // Everything else (hit, crashed, fault, joined, ...) as a message naming the objects
  // that are in the file; an object not (or no longer) in it is named by the text alone.
  line_ = "0,Event=Message|";
  if (entity_live) line_ += AcmiObjectId(e.entity_id) + "|";
  if (e.other_entity_id != 0 && Live(e.other_entity_id)) line_ += AcmiObjectId(e.other_entity_id) + "|";
  line_ += EventText(e.text.empty() ? type : e.text);
  WriteLine(line_);
}

void AcmiEncoder::Declare(std::uint32_t entity, Object& o) {
  const auto it = entities_.find(entity);
  o.entity = it == entities_.end() ? nullptr : &it->second;
  if (o.entity == nullptr) {
    line_ += ",Type=Misc+Minor,Name=Object " + std::to_string(entity);
  } else if (IsTarget(o.entity)) {
    const Looks looks = LooksOf(*o.entity);
    line_ += ",Type=" + AcmiEscape(looks.type) + ",Name=" + AcmiEscape(looks.name);
    if (!o.entity->callsign.empty()) line_ += ",CallSign=" + AcmiEscape(o.entity->callsign);
    line_ += ",Coalition=Enemies,Color=Red";
  } else {
    const Looks looks = LooksOf(*o.entity);
    line_ += ",Type=" + AcmiEscape(looks.type) + ",Name=" + AcmiEscape(looks.name);
    if (!o.entity->callsign.empty())
      line_ += ",Pilot=" + AcmiEscape(o.entity->callsign) + ",CallSign=" + AcmiEscape(o.entity->callsign);
    line_ += ",Coalition=Allies,Color=Blue";
  }
  // Which of its effectors Tacview shows as a ratio property.
  for (int r = 0; r < kRatioCount; ++r) {
    o.ratio_effector[r] = -1;
    if (o.entity == nullptr) continue;
    const auto& names = o.entity->effectors;
    for (std::size_t i = 0; i < names.size() && i < db::kMaxEffectors; ++i)
      if (names[i] == kRatioEffectors[r].effector) o.ratio_effector[r] = static_cast<int>(i);
  }
  o.introduced = true;
  ++introduced_;
}

void AcmiEncoder::Sample(const db::SampleRecord& s) {
  Object& o = objects_[s.entity_id];
  if (o.removed) return;  // an id is never used again after its removal
  double yaw_deg = s.yaw_rad * kDegreesPerRadian;
  if (yaw_deg < 0.0) yaw_deg += 360.0;
  const double transform[6] = {s.longitude_deg - reference_longitude_deg_, s.latitude_deg - reference_latitude_deg_,
                               s.altitude_m,
                               s.roll_rad * kDegreesPerRadian,
                               s.pitch_rad * kDegreesPerRadian,
                               yaw_deg};
  static constexpr int kTransformDecimals[6] = {Decimals::kLonLat, Decimals::kLonLat, Decimals::kAltitude,
                                                Decimals::kAngle,  Decimals::kAngle,  Decimals::kAngle};
  // An object's first transform must be whole: wait for a sample without gaps.
  if (!o.introduced)
    for (const double v : transform)
      if (!std::isfinite(v)) return;

  FrameAt(s.tick);
  line_ = AcmiObjectId(s.entity_id) + ",T=";
  bool changed = !o.introduced;
  for (int i = 0; i < 6; ++i) {
    if (i > 0) line_ += '|';
    if (!std::isfinite(transform[i])) continue;  // unknown: left as it was
    long long q = Quantise(transform[i], kTransformDecimals[i]);
    if (i == 5 && q == 36000) q = 0;  // 359.995 deg and up is north
    if (o.introduced && q == o.transform[i]) continue;
    o.transform[i] = q;
    changed = true;
    AppendFixed(line_, q, kTransformDecimals[i]);
  }
  if (!changed) line_.resize(line_.size() - 8);  // nothing in T=: drop ",T=|||||"
  if (!o.introduced) Declare(s.entity_id, o);

  if (o.entity != nullptr && o.entity->kind == "aircraft") {
    const bool has_air = std::isfinite(s.mach) && std::isfinite(s.airspeed_mps);
    double values[kPropertyCount];
    values[kAoa] = s.alpha_rad * kDegreesPerRadian;
    values[kIas] = has_air ? CalibratedAirspeed(s.mach, s.altitude_m) : std::nan("");
    values[kTas] = s.airspeed_mps;
    values[kMach] = s.mach;
    values[kThrottle] = s.throttle;
    for (int r = 0; r < kRatioCount; ++r)
      values[kFirstRatio + r] = o.ratio_effector[r] < 0 ? std::nan("") : s.effectors[static_cast<std::size_t>(o.ratio_effector[r])];
    values[kVerticalG] = s.nz_g;
    const auto name = [](int p) -> std::string_view {
      static constexpr std::string_view kFixed[] = {"AOA", "IAS", "TAS", "Mach", "Throttle"};
      if (p < kFirstRatio) return kFixed[p];
      if (p < kVerticalG) return kRatioEffectors[p - kFirstRatio].property;
      return "VerticalGForce";
    };
    const auto decimals = [](int p) {
      static constexpr int kFixed[] = {Decimals::kAngle, Decimals::kSpeed, Decimals::kSpeed, Decimals::kRatio,
                                       Decimals::kRatio};
      if (p < kFirstRatio) return kFixed[p];
      return p < kVerticalG ? Decimals::kRatio : Decimals::kG;
    };
    for (int p = 0; p < kPropertyCount; ++p) {
      if (!std::isfinite(values[p])) continue;
      const long long q = Quantise(values[p], decimals(p));
      if (o.property_written[p] && q == o.property[p]) continue;
      o.property[p] = q;
      o.property_written[p] = true;
      line_ += ',';
      line_ += name(p);
      line_ += '=';
      AppendFixed(line_, q, decimals(p));
      changed = true;
    }
  }
  if (changed) WriteLine(line_);
}

}  // namespace sortie::debrief
