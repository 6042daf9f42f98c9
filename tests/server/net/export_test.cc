// The debrief exports of a session recorded the way the server records it: the
// Simulation (World, gunnery, scores) writing through the Recorder into a real SQLite
// file, one F-16 strafing a truck to destruction while a second target survives. The
// ACMI text is parsed back by a strict reader and compared with the database; the zip
// form, the CSV files and the failure paths are checked.
#include <zip.h>

#include <fstream>
#include <map>
#include <regex>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "client/bot/strafe.h"
#include "client/ctl/export_command.h"
#include "db/export/acmi_encoder.h"
#include "db/export/debrief_report.h"
#include "db/export/session_export.h"
#include "db/recorder.h"
#include "server/net/recorder_log.h"
#include "server/net/simulation.h"
#include "tests/support/acmi_reader.h"
#include "tests/support/server_process.h"
#include "tests/support/test_assets.h"
#include "tests/support/test_world.h"
#include "shared/vehicle/f16/f16_vehicle.h"

namespace sortie::server {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

constexpr ConnectionId kInstructor = 1, kTrainee = 2;

std::string ReadFile(const fs::path& path) { return testing::detail::ReadWholeFile(path); }

// Files in `dir` whose names contain ".tmp-": what a failed export must not leave.
std::vector<std::string> Leftovers(const fs::path& dir) {
  std::vector<std::string> left;
  for (const auto& entry : fs::recursive_directory_iterator(dir))
    if (entry.path().filename().string().find(".tmp-") != std::string::npos) left.push_back(entry.path());
  return left;
}

// One recorded strafing session in a fresh database file, shared by the tests.
class RecordedSession : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    directory_ = new fs::path(testing::UniqueTestDirectory(fs::temp_directory_path() / "sortie-tests", "export"));
    database_ = new fs::path(*directory_ / "range.db");
    auto store = db::SessionStore::Open(*database_);
    ASSERT_TRUE(store.has_value()) << store.error().message;
    db::Recorder recorder(std::move(*store), {});
    RecorderLog log(recorder);
    std::mutex trimmed_mutex;
    std::vector<Inbound> trimmed;
    TrimWorker trims([&](Inbound done) {
      std::lock_guard lock(trimmed_mutex);
      trimmed.push_back(std::move(done));
    });
    Simulation sim(testing::TestAssets(), log, trims, {});
    std::uint64_t loop_tick = 1;
    const auto request = [&](ConnectionId from, decltype(Inbound::body) body) {
      sim.Handle({from, 1, std::move(body)});
      sim.Tick(loop_tick++);
      (void)sim.TakeOutbound();
    };
    sim.Handle({kInstructor, 0, ConnectionOpened{v1::ROLE_INSTRUCTOR, "range-control"}});
    sim.Handle({kTrainee, 0, ConnectionOpened{v1::ROLE_TRAINEE, "station-1"}});

    CreateSessionRequest create;
    create.config.name = "strafe, low level";  // a comma to escape
    create.config.origin = {22.99, 120.21, 10.0};
    create.config.join_code = "424242";
    create.origin = *geodesy::RangeOrigin::Make(create.config.origin);
    create.terrain = {&testing::FlatTerrain(10.0), nullptr};
    create.spawn = testing::TestSpawn(180.0, 500.0);
    request(kInstructor, std::move(create));
    session_ = 1;
    const auto place = [&](const char* mesh, double north, double east, const char* label) {
      v1::InstructorCommand c;
      c.set_session_id(session_);
      auto* p = c.mutable_place_targets();
      p->set_mesh(mesh);
      p->mutable_at()->set_north_m(north);
      p->mutable_at()->set_east_m(east);
      p->set_count(1);
      p->set_heading_deg(17.0);
      p->set_label(label);
      request(kInstructor, CommandRequest{session_, c});
    };
    place("truck", 4500, 0, "truck, north\\east");  // a comma and a backslash to escape
    place("tank", 9000, 3000, "tank-2");
    request(kTrainee, JoinSessionRequest{session_, "424242", "VIPER1", "st-1"});
    v1::InstructorCommand start;
    start.set_session_id(session_);
    start.mutable_start();
    request(kInstructor, CommandRequest{session_, start});

    // The strafing pilot the bots fly, at a station's 100 Hz, until the truck is gone.
    const range::World& world = sim.FindSessionForTest(session_)->GetWorld();
    ASSERT_EQ(world.AircraftList().size(), 1u);
    aircraft_ = world.AircraftList().front().id;  // after the targets' ids
    const auto& f16 = testing::TestAssets().Vehicles().Get<vehicle::F16Vehicle>();
    bot::StrafePilot pilot(testing::TestAssets().RoundGun(), testing::TestAssets().RoundBallistics(),
                           bot::RateStick(vehicle::F16Vehicle::RateShaping(f16, control::ControlMode::kNormal)));
    std::uint32_t sequence = 0;
    std::uint64_t destroyed_tick = 0;
    for (int tick = 0; tick < 120'000; ++tick) {
      if (tick % 10 == 0 && world.Find(aircraft_) != nullptr) {
        std::vector<bot::StrafeTarget> seen;
        for (const range::Target& t : world.Targets())
          if (t.mesh_name == "truck") seen.push_back({t.id, t.pose.position_ned_m, range::TargetVelocity(t, 0.001)});
        const bot::StrafeCommand c = pilot.Next(world.Sample(*world.Find(aircraft_)), seen, 0.01);
        range::PilotInput in;
        in.sequence = ++sequence;
        in.controls.stick = c.stick;
        in.trigger = c.trigger;
        sim.Handle({kTrainee, 0, InputRequest{in}});
      }
      sim.Tick(loop_tick++);
      (void)sim.TakeOutbound();
      const bool truck_left = std::none_of(world.Targets().begin(), world.Targets().end(),
                                           [](const range::Target& t) { return t.mesh_name == "truck"; });
      if (truck_left && destroyed_tick == 0) destroyed_tick = world.CurrentTick();
      if (destroyed_tick != 0 && world.CurrentTick() > destroyed_tick + 2000) break;
      // Half-way, an export from a read-only store while the recorder writes.
      if (tick == 5000) {
        recorder.Flush();
        auto reader = db::SessionStore::Open(*database_, {.read_only = true});
        ASSERT_TRUE(reader.has_value()) << reader.error().message;
        auto live = debrief::ExportAcmi(*reader, session_, *directory_ / "running.acmi", false);
        ASSERT_TRUE(live.has_value()) << live.error().message;
        running_samples_ = live->samples;
      }
    }
    ASSERT_NE(destroyed_tick, 0u) << "the truck was never destroyed; tick " << world.CurrentTick() << ", state "
                                  << static_cast<int>(sim.FindSessionForTest(session_)->State()) << ", aircraft "
                                  << world.AircraftList().size() << ", targets " << world.Targets().size() << ", inputs "
                                  << sim.Stats().inputs_applied << ", rounds " << (world.Scores().Find(aircraft_) ? world.Scores().Find(aircraft_)->rounds_fired : 0);
    v1::InstructorCommand end;
    end.set_session_id(session_);
    end.mutable_end();
    request(kInstructor, CommandRequest{session_, end});
    recorder.Flush();
  }

  static void TearDownTestSuite() {
    std::error_code ignored;
    if (std::getenv("SORTIE_KEEP_EXPORTS") == nullptr) fs::remove_all(*directory_, ignored);
    delete directory_;
    delete database_;
  }

  static db::SessionStore Reader() {
    auto store = db::SessionStore::Open(*database_, {.read_only = true});
    EXPECT_TRUE(store.has_value()) << store.error().message;
    return std::move(*store);
  }

  static fs::path* directory_;
  static fs::path* database_;
  static db::SessionId session_;
  static std::uint32_t aircraft_;
  static std::uint64_t running_samples_;
};

fs::path* RecordedSession::directory_ = nullptr;
fs::path* RecordedSession::database_ = nullptr;
db::SessionId RecordedSession::session_ = 0;
std::uint32_t RecordedSession::aircraft_ = 0;
std::uint64_t RecordedSession::running_samples_ = 0;

TEST_F(RecordedSession, AcmiParsesStrictlyAndRoundTripsTheSamples) {
  const db::SessionStore store = Reader();
  const fs::path out = *directory_ / "strafe.txt.acmi";
  const auto summary = debrief::ExportAcmi(store, session_, out, false);
  ASSERT_TRUE(summary.has_value()) << summary.error().message;
  EXPECT_EQ(summary->objects, 3u);  // the F-16, the truck, the tank
  EXPECT_GT(summary->samples, 1000u);
  const std::string text = ReadFile(out);
  EXPECT_EQ(summary->bytes, text.size());
  ASSERT_EQ(text.rfind("\xEF\xBB\xBF" "FileType=text/acmi/tacview\nFileVersion=2.2\n", 0), 0u);

  std::string error;
  const testing::AcmiFile acmi = testing::ReadAcmi(text, error);
  ASSERT_EQ(error, "");
  // The header: every global property the issue names, one per line.
  for (const char* key : {"ReferenceTime", "ReferenceLongitude", "ReferenceLatitude", "Title", "DataSource",
                          "DataRecorder", "Author", "Category"})
    EXPECT_TRUE(acmi.globals.contains(key)) << key;
  const auto session = store.GetSession(session_);
  ASSERT_TRUE(session.has_value());
  EXPECT_EQ(acmi.globals.at("ReferenceTime"), session->started_utc);
  EXPECT_TRUE(std::regex_match(acmi.globals.at("ReferenceTime"),
                               std::regex(R"([0-9]{4}-[0-9]{2}-[0-9]{2}T[0-9]{2}:[0-9]{2}:[0-9]{2}(\.[0-9]+)?Z)")))
      << acmi.globals.at("ReferenceTime");
  EXPECT_EQ(acmi.globals.at("Title"), "strafe, low level");
  EXPECT_EQ(acmi.globals.at("ReferenceLongitude"), "120");
  EXPECT_EQ(acmi.globals.at("ReferenceLatitude"), "23");
  EXPECT_EQ(acmi.globals.at("Author"), "Sortie range instructor");  // the store keeps no instructor name

  // The objects: the aircraft with its pilot, the targets with their escaped labels.
  const auto entities = store.Entities(session_);
  ASSERT_TRUE(entities.has_value());
  std::map<std::uint64_t, db::EntityRecord> by_id;
  for (const auto& e : *entities) by_id[e.entity_id] = e;
  std::uint64_t truck = 0, tank = 0;
  for (const auto& [id, e] : by_id) {
    if (e.type == "truck") truck = id;
    if (e.type == "tank") tank = id;
  }
  ASSERT_TRUE(acmi.introduced.contains(aircraft_) && acmi.introduced.contains(truck) && acmi.introduced.contains(tank));
  const auto first_state = [&](std::uint64_t id) {
    for (const auto& [key, state] : acmi.states)
      if (key.first == id) return state;
    return testing::AcmiObjectState{};
  };
  EXPECT_EQ(first_state(aircraft_).properties.at("Type"), "Air+FixedWing");
  EXPECT_EQ(first_state(aircraft_).properties.at("Pilot"), "VIPER1");
  EXPECT_EQ(first_state(aircraft_).properties.at("Coalition"), "Allies");
  EXPECT_EQ(first_state(truck).properties.at("Type"), "Ground+Vehicle");
  EXPECT_EQ(first_state(truck).properties.at("CallSign"), "truck, north\\east");
  EXPECT_EQ(first_state(tank).properties.at("Coalition"), "Enemies");

  // The truck: hit (messages naming it and the shooter), destroyed, then removed; the
  // tank stays.
  int hit_messages = 0, destroyed = 0;
  for (const auto& e : acmi.events) {
    if (e.type == "Message" && e.ids == std::vector<std::uint64_t>{truck, aircraft_}) ++hit_messages;
    if (e.type == "Destroyed") {
      ++destroyed;
      EXPECT_EQ(e.ids, std::vector<std::uint64_t>{truck});
    }
  }
  EXPECT_EQ(hit_messages, 30);
  EXPECT_EQ(destroyed, 1);
  EXPECT_TRUE(acmi.removed.contains(truck));
  EXPECT_FALSE(acmi.removed.contains(tank));
  EXPECT_THAT(text, HasSubstr("\n0,Event=Destroyed|" + debrief::AcmiObjectId(truck) + "|"));
  EXPECT_THAT(text, HasSubstr("\n-" + debrief::AcmiObjectId(truck) + "\n"));

  // Every aircraft sample's transform and air data, as the reader rebuilt them at its
  // tick, within half the written quantum (plus a hair for the binary sum of the
  // reference and the offset). The truck's samples until it was destroyed, too.
  using D = debrief::AcmiEncoder::Decimals;
  const double half_lonlat = 0.5e-7 + 1e-12, half_alt = 0.005 + 1e-9, half_angle = 0.005 + 1e-9;
  std::size_t compared = 0;
  static_assert(D::kLonLat == 7 && D::kAltitude == 2 && D::kAngle == 2);
  auto walked = store.ForEachSample(session_, [&](const db::SampleRecord& s) {
    if (acmi.removed.contains(s.entity_id)) return true;  // never after its removal
    const auto it = acmi.states.find({s.entity_id, static_cast<std::int64_t>(s.tick)});
    if (it == acmi.states.end()) {
      // A target standing still writes nothing new; aircraft always move.
      EXPECT_NE(s.entity_id, aircraft_) << "no state for the aircraft at tick " << s.tick;
      return true;
    }
    const double* t = it->second.t;
    double yaw = s.yaw_rad * 180.0 / M_PI;
    if (yaw < 0) yaw += 360.0;
    EXPECT_NEAR(t[0], s.longitude_deg, half_lonlat) << s.tick;
    EXPECT_NEAR(t[1], s.latitude_deg, half_lonlat) << s.tick;
    EXPECT_NEAR(t[2], s.altitude_m, half_alt) << s.tick;
    EXPECT_NEAR(t[3], s.roll_rad * 180.0 / M_PI, half_angle) << s.tick;
    EXPECT_NEAR(t[4], s.pitch_rad * 180.0 / M_PI, half_angle) << s.tick;
    if (yaw < 359.99) {
      EXPECT_NEAR(t[5], yaw, half_angle) << s.tick;
    }
    if (s.entity_id == aircraft_) {
      EXPECT_NEAR(std::stod(it->second.properties.at("TAS")), s.airspeed_mps, 0.05 + 1e-9);
      EXPECT_NEAR(std::stod(it->second.properties.at("Mach")), s.mach, 0.0005 + 1e-12);
      EXPECT_NEAR(std::stod(it->second.properties.at("AOA")), s.alpha_rad * 180 / M_PI, half_angle);
      // Calibrated below true airspeed at 500 m, by about the density ratio's root.
      const double ias = std::stod(it->second.properties.at("IAS"));
      EXPECT_LT(ias, s.airspeed_mps);
      EXPECT_GT(ias, 0.96 * s.airspeed_mps);
    }
    ++compared;
    return !::testing::Test::HasFailure();  // one failure is enough to read
  });
  ASSERT_TRUE(walked.has_value());
  EXPECT_GT(compared, 1000u);
  // The export made while the session ran was a smaller, complete file.
  EXPECT_GT(running_samples_, 0u);
  EXPECT_LT(running_samples_, summary->samples);
  std::string running_error;
  (void)testing::ReadAcmi(ReadFile(*directory_ / "running.acmi"), running_error);
  EXPECT_EQ(running_error, "");
}

TEST_F(RecordedSession, AnAbortedSessionExportsAsWell) {
  // The same recording, as a server killed mid-session leaves it (marked aborted at
  // its next start), in a copy of the file.
  const fs::path copy = *directory_ / "aborted.db";
  fs::copy_file(*database_, copy, fs::copy_options::overwrite_existing);
  {
    auto writer = db::SessionStore::Open(copy);
    ASSERT_TRUE(writer.has_value()) << writer.error().message;
    ASSERT_TRUE(writer->UpdateSessionState(session_, db::SessionState::kAborted, db::UtcNow(), 0).has_value());
  }
  auto store = db::SessionStore::Open(copy, {.read_only = true});
  ASSERT_TRUE(store.has_value());
  const auto summary = debrief::ExportAcmi(*store, session_, *directory_ / "aborted.acmi", false);
  ASSERT_TRUE(summary.has_value()) << summary.error().message;
  std::string error;
  const testing::AcmiFile acmi = testing::ReadAcmi(ReadFile(*directory_ / "aborted.acmi"), error);
  EXPECT_EQ(error, "");
  EXPECT_THAT(acmi.globals.at("Comments"), HasSubstr("aborted"));
  EXPECT_EQ(acmi.introduced.size(), 3u);
}

TEST_F(RecordedSession, ZipFormHoldsTheSameTextAsItsOneMember) {
  const db::SessionStore store = Reader();
  ASSERT_TRUE(debrief::ExportAcmi(store, session_, *directory_ / "plain.acmi", false).has_value());
  const fs::path out = *directory_ / "strafe.zip.acmi";
  const auto summary = debrief::ExportAcmi(store, session_, out, true);
  ASSERT_TRUE(summary.has_value()) << summary.error().message;
  int code = 0;
  zip_t* za = zip_open(out.c_str(), ZIP_RDONLY, &code);
  ASSERT_NE(za, nullptr) << code;
  ASSERT_EQ(zip_get_num_entries(za, 0), 1);
  EXPECT_STREQ(zip_get_name(za, 0, 0), "strafe.txt.acmi");
  zip_stat_t st;
  ASSERT_EQ(zip_stat_index(za, 0, 0, &st), 0);
  EXPECT_EQ(st.comp_method, ZIP_CM_DEFLATE);
  std::string member(st.size, '\0');
  zip_file_t* f = zip_fopen_index(za, 0, 0);
  ASSERT_NE(f, nullptr);
  EXPECT_EQ(zip_fread(f, member.data(), st.size), static_cast<zip_int64_t>(st.size));
  zip_fclose(f);
  zip_close(za);
  EXPECT_EQ(member, ReadFile(*directory_ / "plain.acmi"));
  EXPECT_LT(summary->bytes * 3, member.size());  // text compresses well
  EXPECT_TRUE(Leftovers(*directory_).empty());
}

TEST_F(RecordedSession, CsvHasTacviewsHeaderAndOneRowPerSample) {
  const db::SessionStore store = Reader();
  const fs::path dir = *directory_ / "csv";
  const auto summary = debrief::ExportCsv(store, session_, dir);
  ASSERT_TRUE(summary.has_value()) << summary.error().message;
  ASSERT_EQ(summary->files.size(), 1u);  // one aircraft; targets have none
  EXPECT_EQ(summary->files[0], dir / "F-16C (VIPER1) [Blue].csv");
  std::ifstream in(summary->files[0]);
  std::string header;
  std::getline(in, header);
  EXPECT_EQ(header.rfind("Time,Longitude,Latitude,Altitude,Roll (deg),Pitch (deg),Yaw (deg),", 0), 0u);
  const std::size_t columns = std::count(header.begin(), header.end(), ',') + 1;
  std::size_t rows = 0;
  std::vector<db::Tick> ticks;
  for (std::string row; std::getline(in, row); ++rows) {
    ASSERT_EQ(static_cast<std::size_t>(std::count(row.begin(), row.end(), ',')) + 1, columns) << row;
    ticks.push_back(static_cast<db::Tick>(std::llround(std::stod(row) * 1000)));
  }
  std::vector<db::Tick> sampled;
  ASSERT_TRUE(store.ForEachSample(session_, [&](const db::SampleRecord& s) {
                     if (s.entity_id == aircraft_) sampled.push_back(s.tick);
                     return true;
                   }).has_value());
  EXPECT_EQ(rows, sampled.size());
  EXPECT_EQ(ticks, sampled);
}

TEST_F(RecordedSession, BadRequestsFailClearlyAndLeaveNothingBehind) {
  const db::SessionStore store = Reader();
  // An unknown session.
  const auto unknown = debrief::ExportAcmi(store, 99, *directory_ / "none.acmi", false);
  ASSERT_FALSE(unknown.has_value());
  EXPECT_THAT(unknown.error().message, HasSubstr("99"));
  EXPECT_FALSE(fs::exists(*directory_ / "none.acmi"));
  // An output that cannot be written: a missing directory, a read-only one.
  const auto missing = debrief::ExportAcmi(store, session_, *directory_ / "no" / "such" / "x.acmi", true);
  ASSERT_FALSE(missing.has_value());
  EXPECT_THAT(missing.error().message, HasSubstr("cannot"));
  const fs::path locked = *directory_ / "locked";
  fs::create_directories(locked);
  fs::permissions(locked, fs::perms::owner_read | fs::perms::owner_exec);
  if (::access(locked.c_str(), W_OK) != 0) {  // (root writes anywhere)
    for (bool zip : {false, true}) {
      const auto denied = debrief::ExportAcmi(store, session_, locked / "x.acmi", zip);
      ASSERT_FALSE(denied.has_value());
      EXPECT_THAT(denied.error().message, HasSubstr("cannot"));
    }
    EXPECT_FALSE(debrief::ExportCsv(store, session_, locked / "csv").has_value());
  }
  fs::permissions(locked, fs::perms::owner_all);
  EXPECT_TRUE(fs::is_empty(locked));
  EXPECT_TRUE(Leftovers(*directory_).empty());

  // Through the command: exit code 1 and the reason, for an unknown session and for a
  // file that is not a database. (A SQLite file of another schema fails the same Open:
  // tests/db/store_test.cc.)
  std::ostringstream out, err;
  ctl::ExportOptions o{database_->string(), 99, "acmi", (*directory_ / "cli.acmi").string(), false};
  EXPECT_EQ(ctl::RunExport(o, out, err), 1);
  EXPECT_THAT(err.str(), HasSubstr("sortie-ctl: export:"));
  {
    std::ofstream garbage(*directory_ / "garbage.db", std::ios::binary);
    garbage << "this is not a database at all, just some text long enough to look like a header";
  }
  o.database = (*directory_ / "garbage.db").string();
  o.session = session_;
  err.str("");
  EXPECT_EQ(ctl::RunExport(o, out, err), 1);
  EXPECT_THAT(err.str(), HasSubstr("garbage.db"));
  o.database = database_->string();
  err.str("");
  out.str("");
  EXPECT_EQ(ctl::RunExport(o, out, err), 0) << err.str();
  EXPECT_THAT(out.str(), HasSubstr("exported"));
  EXPECT_TRUE(fs::exists(*directory_ / "cli.acmi"));
}

TEST_F(RecordedSession, DebriefAgreesWithTheStoredScoresAndDrawsItsReport) {
  const db::SessionStore store = Reader();
  const auto summary = debrief::Debrief(store, session_);
  ASSERT_TRUE(summary.has_value()) << summary.error().message;
  ASSERT_EQ(summary->aircraft.size(), 1u);
  const debrief::AircraftDebrief& a = summary->aircraft[0];
  // Counted from the events, equal to what the server saved as the score at the end.
  const auto scores = store.Scores(session_);
  ASSERT_TRUE(scores.has_value());
  ASSERT_EQ(scores->size(), 1u);
  const db::ScoreRecord& score = scores->front();
  EXPECT_EQ(a.rounds_fired, score.rounds_fired);
  EXPECT_EQ(a.hits, score.hits);
  EXPECT_EQ(a.hits, 30u);
  EXPECT_EQ(a.kills, score.targets_destroyed);
  ASSERT_EQ(a.seconds_to_kill.size(), 1u);
  ASSERT_EQ(score.kills.size(), 1u);
  EXPECT_DOUBLE_EQ(a.seconds_to_kill[0], static_cast<double>(score.kills[0].tick - score.first_round_tick) / 1000.0);
  EXPECT_NEAR(a.Accuracy(), 30.0 / score.rounds_fired, 1e-12);
  EXPECT_EQ(summary->targets, 2u);
  EXPECT_EQ(summary->targets_destroyed, 1u);
  // The flying: a pull-out from a dive (more than 1 g), no crash, above the ground
  // and below the 500 m it started at.
  EXPECT_GT(a.max_g, 1.5);
  EXPECT_EQ(a.crashes, 0u);
  EXPECT_GT(a.min_height_m, 0.0);
  EXPECT_LT(a.min_height_m, 490.0);

  std::ostringstream table;
  debrief::PrintDebrief(*summary, table);
  EXPECT_THAT(table.str(), HasSubstr("VIPER1"));
  EXPECT_THAT(table.str(), HasSubstr("1 of 2 targets destroyed"));

  const fs::path dir = *directory_ / "debrief";
  const auto files = debrief::WriteDebriefReport(store, *summary, dir);
  ASSERT_TRUE(files.has_value()) << files.error().message;
  ASSERT_EQ(files->size(), 3u);  // the page, the map, the aircraft's plots
  const std::string page = ReadFile(dir / "index.html");
  EXPECT_THAT(page, HasSubstr("<td>VIPER1</td><td>" + std::to_string(score.rounds_fired) + "</td><td>30</td>"));
  for (const fs::path& f : *files) {
    ASSERT_TRUE(fs::exists(f)) << f;
    if (f.extension() == ".png") {
      EXPECT_EQ(ReadFile(f).substr(0, 8), "\x89PNG\r\n\x1a\n") << f;
      EXPECT_THAT(page, HasSubstr("src=\"" + f.filename().string() + "\""));
    }
  }
  // The hit markers are where the rounds struck: at the truck.
  const std::string hits = ReadFile(dir / "hits.dat");
  EXPECT_EQ(std::count(hits.begin(), hits.end(), '\n'), 30);
  // A report is never written over another, and an unknown session is named.
  const auto again = debrief::WriteDebriefReport(store, *summary, dir);
  ASSERT_FALSE(again.has_value());
  EXPECT_THAT(again.error().message, HasSubstr("not an empty directory"));
  EXPECT_FALSE(debrief::Debrief(store, 99).has_value());
  EXPECT_TRUE(Leftovers(*directory_).empty());
  std::ostringstream out, err;
  EXPECT_EQ(ctl::RunDebrief({database_->string(), 99, ""}, out, err), 1);
  EXPECT_THAT(err.str(), HasSubstr("sortie-ctl: debrief:"));
}

TEST(AcmiText, EscapingAndIds) {
  EXPECT_EQ(debrief::AcmiEscape("a,b\\c\nd"), "a\\,b\\\\c\\\nd");
  EXPECT_EQ(debrief::AcmiEscape("tab\there"), "tab here");
  EXPECT_EQ(debrief::AcmiObjectId(0), "0");
  EXPECT_EQ(debrief::AcmiObjectId(255), "ff");
  EXPECT_EQ(debrief::AcmiObjectId(0x1000000a1ull), "1000000a1");
  // Calibrated airspeed: equal to true at sea level; the published standard-atmosphere
  // ratio at 10,000 ft (sigma 0.7385) gives about 0.86 of true at low Mach.
  EXPECT_NEAR(debrief::CalibratedAirspeed(0.3, 0.0), 0.3 * 340.294, 0.05);
  EXPECT_NEAR(debrief::CalibratedAirspeed(0.3, 3048.0) / (0.3 * 328.58), std::sqrt(0.7385), 0.01);
}

}  // namespace
}  // namespace sortie::server
