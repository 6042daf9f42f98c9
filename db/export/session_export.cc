#include "db/export/session_export.h"

#include <unistd.h>
#include <zip.h>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <map>
#include <memory>
#include <numbers>
#include <optional>
#include <set>
#include <string>
#include <system_error>

#include "db/export/acmi_encoder.h"

namespace sortie::debrief {
namespace {

namespace fs = std::filesystem;

// A file written under a temporary name beside its destination: removed unless
// Commit renamed it into place.
class PendingFile {
 public:
  explicit PendingFile(fs::path destination)
      : destination_(std::move(destination)),
        temporary_(destination_.string() + ".tmp-" + std::to_string(::getpid())) {}
  PendingFile(const PendingFile&) = delete;
  PendingFile& operator=(const PendingFile&) = delete;
  ~PendingFile() {
    if (!committed_) {
      std::error_code ignored;
      fs::remove(temporary_, ignored);
    }
  }
  const fs::path& Temporary() const { return temporary_; }
  const fs::path& Destination() const { return destination_; }
  std::expected<void, Error> Commit() {
    std::error_code ec;
    fs::rename(temporary_, destination_, ec);
    if (ec) return std::unexpected(Error{destination_.string() + ": cannot move the finished file into place: " + ec.message()});
    committed_ = true;
    return {};
  }

 private:
  fs::path destination_, temporary_;
  bool committed_ = false;
};

Error CannotWrite(const fs::path& path) {
  return Error{path.string() + ": cannot write: " + std::strerror(errno)};
}

// An output stream with a large buffer (the exports write millions of short lines).
struct OutputFile {
  std::unique_ptr<char[]> buffer = std::make_unique<char[]>(1 << 16);
  std::ofstream stream;
  explicit OutputFile(const fs::path& path) {
    stream.rdbuf()->pubsetbuf(buffer.get(), 1 << 16);
    stream.open(path, std::ios::binary | std::ios::trunc);
  }
};

std::expected<AcmiSource, Error> SourceOf(const db::SessionStore& store, db::SessionId session) {
  AcmiSource source;
  auto record = store.GetSession(session);
  if (!record) return std::unexpected(record.error());
  source.session = *record;
  auto entities = store.Entities(session);
  if (!entities) return std::unexpected(entities.error());
  source.entities = std::move(*entities);
  source.author = "Sortie range instructor";  // the store keeps no instructor's name
  return source;
}

// Writes the session's ACMI text to `path`.
std::expected<ExportSummary, Error> WriteAcmiText(const db::SessionStore& store, db::SessionId session,
                                                  const fs::path& path) {
  auto source = SourceOf(store, session);
  if (!source) return std::unexpected(source.error());
  OutputFile file(path);
  if (!file.stream) return std::unexpected(CannotWrite(path));
  AcmiEncoder encoder(*source, file.stream);
  ExportSummary summary;
  auto replayed = store.Replay(
      session,
      [&](const db::EventRecord& e) {
        ++summary.events;
        encoder.Event(e);
        return static_cast<bool>(file.stream);
      },
      [&](const db::SampleRecord& s) {
        ++summary.samples;
        encoder.Sample(s);
        return static_cast<bool>(file.stream);
      });
  if (!replayed) return std::unexpected(replayed.error());
  file.stream.flush();
  if (!file.stream) return std::unexpected(CannotWrite(path));
  file.stream.close();
  if (!file.stream) return std::unexpected(CannotWrite(path));
  summary.objects = encoder.ObjectsIntroduced();
  return summary;
}

std::expected<void, Error> Zip(const fs::path& text, const std::string& member, const fs::path& archive) {
  int code = 0;
  zip_t* za = zip_open(archive.c_str(), ZIP_CREATE | ZIP_TRUNCATE, &code);
  if (za == nullptr) {
    zip_error_t error;
    zip_error_init_with_code(&error, code);
    const std::string message = zip_error_strerror(&error);
    zip_error_fini(&error);
    return std::unexpected(Error{archive.string() + ": cannot create the zip: " + message});
  }
  const auto fail = [&](const std::string& doing) {
    const std::string message = zip_strerror(za);
    zip_discard(za);
    return std::unexpected(Error{archive.string() + ": " + doing + ": " + message});
  };
  // The member is read from the text file when the archive is closed, a block at a time.
  zip_source_t* source = zip_source_file(za, text.c_str(), 0, -1);  // -1: to the end
  if (source == nullptr) return fail("cannot read " + text.string());
  const zip_int64_t index = zip_file_add(za, member.c_str(), source, ZIP_FL_ENC_UTF_8 | ZIP_FL_OVERWRITE);
  if (index < 0) {
    zip_source_free(source);
    return fail("cannot add " + member);
  }
  if (zip_set_file_compression(za, static_cast<zip_uint64_t>(index), ZIP_CM_DEFLATE, 0) != 0)
    return fail("cannot choose deflate");
  if (zip_close(za) != 0) return fail("cannot write the zip");
  return {};
}

// `name.zip.acmi` holds `name.txt.acmi`; any other name holds itself plus `.txt.acmi`.
std::string MemberName(const fs::path& out) {
  std::string name = out.filename().string();
  for (const char* suffix : {".zip.acmi", ".acmi", ".zip"})
    if (name.size() > std::strlen(suffix) && name.ends_with(suffix)) {
      name.erase(name.size() - std::strlen(suffix));
      break;
    }
  return name + ".txt.acmi";
}

std::uintmax_t SizeOf(const fs::path& path) {
  std::error_code ec;
  const std::uintmax_t size = fs::file_size(path, ec);
  return ec ? 0 : size;
}

// CSV ------------------------------------------------------------------------------

// A name safe in a file name on every system: no separators or reserved characters.
std::string FileSafe(std::string text) {
  for (char& c : text)
    if (c == '/' || c == '\\' || c == ':' || c == '*' || c == '?' || c == '"' || c == '<' || c == '>' ||
        c == '|' || static_cast<unsigned char>(c) < 0x20)
      c = '_';
  return text.empty() ? std::string("unnamed") : text;
}

// The file's type part: the record's display name, else its type's name.
std::string AircraftName(const db::EntityRecord& e) { return e.display_name.empty() ? e.type : e.display_name; }

void AppendNumber(std::string& row, double value, int decimals) {
  row += ',';
  if (!std::isfinite(value)) return;  // unknown: an empty field
  char text[64];
  const int n = std::snprintf(text, sizeof text, "%.*f", decimals, value);
  row.append(text, static_cast<std::size_t>(n));
}

constexpr const char* kCsvHeader =
    "Time,Longitude,Latitude,Altitude,Roll (deg),Pitch (deg),Yaw (deg),AOA (deg),TAS (m/s),IAS (m/s),Mach,"
    "Throttle,VerticalGForce,Health\n";

}  // namespace

std::expected<ExportSummary, Error> ExportAcmi(const db::SessionStore& store, db::SessionId session,
                                               const fs::path& out, bool zip) {
  PendingFile destination(out);
  if (!zip) {
    auto summary = WriteAcmiText(store, session, destination.Temporary());
    if (!summary) return summary;
    if (auto committed = destination.Commit(); !committed) return std::unexpected(committed.error());
    summary->bytes = SizeOf(out);
    summary->files = {out};
    return summary;
  }
  PendingFile text(fs::path(out.string() + ".txt"));
  auto summary = WriteAcmiText(store, session, text.Temporary());
  if (!summary) return summary;
  if (auto zipped = Zip(text.Temporary(), MemberName(out), destination.Temporary()); !zipped)
    return std::unexpected(zipped.error());
  if (auto committed = destination.Commit(); !committed) return std::unexpected(committed.error());
  summary->bytes = SizeOf(out);
  summary->files = {out};
  return summary;
}

std::expected<ExportSummary, Error> ExportCsv(const db::SessionStore& store, db::SessionId session,
                                              const fs::path& dir) {
  auto source = SourceOf(store, session);
  if (!source) return std::unexpected(source.error());
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec || !fs::is_directory(dir)) return std::unexpected(Error{dir.string() + ": cannot create the directory: " + ec.message()});

  // One open file per aircraft (a few dozen at most), opened at its first sample.
  struct AircraftFile {
    std::unique_ptr<PendingFile> pending;
    std::unique_ptr<OutputFile> file;
  };
  std::map<db::EntityId, const db::EntityRecord*> aircraft;
  for (const db::EntityRecord& e : source->entities)
    if (e.kind == "aircraft") aircraft.emplace(e.entity_id, &e);
  std::map<db::EntityId, AircraftFile> files;
  std::set<std::string> names;
  std::optional<Error> failure;
  std::string row;
  ExportSummary summary;
  const auto open = [&](db::EntityId id) -> AircraftFile* {
    const db::EntityRecord& e = *aircraft.at(id);
    const std::string callsign = e.callsign.empty() ? "entity " + std::to_string(id) : e.callsign;
    std::string name = FileSafe(AircraftName(e) + " (" + callsign + ") [Blue].csv");
    if (!names.insert(name).second) {  // two aircraft with one callsign: tell them apart
      name = FileSafe(AircraftName(e) + " (" + callsign + " " + std::to_string(id) + ") [Blue].csv");
      names.insert(name);
    }
    AircraftFile& f = files[id];
    f.pending = std::make_unique<PendingFile>(dir / name);
    f.file = std::make_unique<OutputFile>(f.pending->Temporary());
    f.file->stream << kCsvHeader;
    if (!f.file->stream) {
      failure = CannotWrite(f.pending->Temporary());
      return nullptr;
    }
    return &f;
  };
  constexpr double kDeg = 180.0 / std::numbers::pi;
  auto replayed = store.Replay(
      session, [&](const db::EventRecord&) { return ++summary.events, true; },
      [&](const db::SampleRecord& s) {
        ++summary.samples;
        if (!aircraft.contains(s.entity_id)) return true;  // targets have no CSV
        auto it = files.find(s.entity_id);
        AircraftFile* f = it != files.end() ? &it->second : open(s.entity_id);
        if (f == nullptr) return false;
        row.clear();
        row += std::to_string(s.tick / 1000) + '.';
        const std::string ms = std::to_string(s.tick % 1000);
        row.append(3 - ms.size(), '0');
        row += ms;
        double yaw = s.yaw_rad * kDeg;
        if (yaw < 0.0) yaw += 360.0;
        AppendNumber(row, s.longitude_deg, 7);
        AppendNumber(row, s.latitude_deg, 7);
        AppendNumber(row, s.altitude_m, 2);
        AppendNumber(row, s.roll_rad * kDeg, 2);
        AppendNumber(row, s.pitch_rad * kDeg, 2);
        AppendNumber(row, yaw, 2);
        AppendNumber(row, s.alpha_rad * kDeg, 2);
        AppendNumber(row, s.airspeed_mps, 1);
        AppendNumber(row, std::isfinite(s.mach) ? CalibratedAirspeed(s.mach, s.altitude_m) : s.mach, 1);
        AppendNumber(row, s.mach, 3);
        AppendNumber(row, s.throttle, 3);
        AppendNumber(row, s.nz_g, 2);
        row += ',' + std::to_string(s.health) + '\n';
        f->file->stream << row;
        if (!f->file->stream) {
          failure = CannotWrite(f->pending->Temporary());
          return false;
        }
        return true;
      });
  if (!replayed) return std::unexpected(replayed.error());
  if (failure) return std::unexpected(*failure);
  // Every file complete before any is moved into place.
  for (auto& [id, f] : files) {
    f.file->stream.close();
    if (!f.file->stream) return std::unexpected(CannotWrite(f.pending->Temporary()));
  }
  for (auto& [id, f] : files) {
    if (auto committed = f.pending->Commit(); !committed) return std::unexpected(committed.error());
    summary.bytes += SizeOf(f.pending->Destination());
    summary.files.push_back(f.pending->Destination());
  }
  summary.objects = files.size();
  return summary;
}

}  // namespace sortie::debrief
