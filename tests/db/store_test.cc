// The session store against real SQLite files: migration and reopen, every way an open
// can fail (each with its message), the round trip of every record with all its fields,
// streaming 100k samples in (tick, entity) order, batches that fail as a whole, a full
// disk, the write-failure hook, and reading while another connection writes.
#include "db/store.h"

#include <SQLiteCpp/Database.h>
#include <SQLiteCpp/Statement.h>
#include <gmock/gmock.h>
#include <grp.h>
#include <gtest/gtest.h>
#include <pwd.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <random>
#include <set>
#include <string>
#include <vector>

namespace sortie::db {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using ::testing::Not;

// ---------------------------------------------------------------------------------------
// Fixture and helpers.

// A fresh directory per test under ::testing::TempDir(), removed afterwards.
class StoreTest : public ::testing::Test {
 protected:
  StoreTest() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::path(::testing::TempDir()) / ("sortie_db_" + std::string(info->test_suite_name()) +
                                             "_" + info->name() + "_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    // Readable by the unprivileged child of RunUnprivileged.
    fs::permissions(dir_, fs::perms::owner_all | fs::perms::group_read | fs::perms::group_exec |
                              fs::perms::others_read | fs::perms::others_exec);
  }
  ~StoreTest() override {
    std::error_code ec;
    fs::permissions(dir_, fs::perms::owner_all, fs::perm_options::add, ec);
    fs::remove_all(dir_, ec);
  }

  fs::path File(const std::string& name = "sortie.db") const { return dir_ / name; }

  fs::path dir_;
};

// What Open says, expecting it to fail.
std::string OpenError(const fs::path& path, const StoreOptions& options = {}) {
  auto store = SessionStore::Open(path, options);
  EXPECT_FALSE(store.has_value()) << path << " opened";
  return store ? std::string("(opened)") : store.error().message;
}

StoreOptions ReadOnly() {
  StoreOptions options;
  options.read_only = true;
  options.busy_timeout_ms = 50;
  return options;
}

StoreOptions ShortTimeout() {
  StoreOptions options;
  options.busy_timeout_ms = 50;
  return options;
}

SessionRecord MakeSession(const std::string& name) {
  SessionRecord s;
  s.name = name;
  s.state = SessionState::kCreated;
  s.created_utc = "2026-12-12T07:16:06.123Z";
  s.origin_latitude_deg = 36.2358;
  s.origin_longitude_deg = -115.0342;
  s.origin_altitude_m = 570.5;
  s.snapshot_rate_hz = 30;
  s.sample_rate_hz = 25;
  s.crash_policy = "respawn";
  s.last_tick = 0;
  return s;
}

// Every real field of a sample, to fill and compare them all.
constexpr double SampleRecord::*kReals[] = {
    &SampleRecord::north_m,
    &SampleRecord::east_m,
    &SampleRecord::down_m,
    &SampleRecord::latitude_deg,
    &SampleRecord::longitude_deg,
    &SampleRecord::altitude_m,
    &SampleRecord::qw,
    &SampleRecord::qx,
    &SampleRecord::qy,
    &SampleRecord::qz,
    &SampleRecord::roll_rad,
    &SampleRecord::pitch_rad,
    &SampleRecord::yaw_rad,
    &SampleRecord::v_north_mps,
    &SampleRecord::v_east_mps,
    &SampleRecord::v_down_mps,
    &SampleRecord::airspeed_mps,
    &SampleRecord::alpha_rad,
    &SampleRecord::beta_rad,
    &SampleRecord::mach,
    &SampleRecord::p_radps,
    &SampleRecord::q_radps,
    &SampleRecord::r_radps,
    &SampleRecord::throttle,
    &SampleRecord::nz_g,
};
static_assert(sizeof(SampleRecord) == 16 + (std::size(kReals) + kMaxEffectors) * sizeof(double) + 8,
              "a SampleRecord field is missing from kReals");

// A sample whose every field differs from every other field and from other samples'.
SampleRecord MakeSample(SessionId session, EntityId entity, Tick tick) {
  SampleRecord s;
  s.session_id = session;
  s.entity_id = entity;
  s.tick = tick;
  int k = 0;
  for (auto field : kReals)
    s.*field = static_cast<double>(tick) * 0.001 + entity * 1000.0 + (++k) / 64.0 - 7.3;
  for (double& effector : s.effectors) effector = static_cast<double>(tick) * 0.001 + entity * 1000.0 + (++k) / 64.0 - 7.3;
  s.health = 100 - static_cast<std::uint32_t>(tick % 100);
  s.flags = (entity << 8) | static_cast<std::uint32_t>(tick & 0xff);
  return s;
}

bool SameReal(double a, double b) { return (std::isnan(a) && std::isnan(b)) || a == b; }

void ExpectSameSample(const SampleRecord& got, const SampleRecord& want) {
  EXPECT_EQ(got.session_id, want.session_id);
  EXPECT_EQ(got.entity_id, want.entity_id);
  EXPECT_EQ(got.tick, want.tick);
  for (std::size_t i = 0; i < std::size(kReals); ++i)
    EXPECT_TRUE(SameReal(got.*kReals[i], want.*kReals[i]))
        << "real field " << i << ": " << got.*kReals[i] << " vs " << want.*kReals[i];
  for (std::size_t i = 0; i < kMaxEffectors; ++i)
    EXPECT_TRUE(SameReal(got.effectors[i], want.effectors[i])) << "effector " << i;
  EXPECT_EQ(got.health, want.health);
  EXPECT_EQ(got.flags, want.flags);
}

std::vector<SampleRecord> ReadAllSamples(const SessionStore& store, SessionId session) {
  std::vector<SampleRecord> samples;
  const auto read = store.ForEachSample(session, [&](const SampleRecord& s) {
    samples.push_back(s);
    return true;
  });
  EXPECT_TRUE(read.has_value()) << read.error().message;
  return samples;
}

void WriteBytes(const fs::path& path, std::streamoff offset, std::size_t count,
                std::uint32_t seed) {
  std::mt19937 random(seed);
  std::vector<char> bytes(count);
  for (char& b : bytes) b = static_cast<char>(random() & 0xff);
  std::fstream file(path, std::ios::in | std::ios::out | std::ios::binary);
  if (!file) file.open(path, std::ios::out | std::ios::binary);
  file.seekp(offset);
  file.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

// Root writes through any permission bits, so when the tests run as root (containers),
// the permission cases run in a child process as user nobody. Returns `body`'s result.
std::string RunUnprivileged(const std::function<std::string()>& body) {
  if (::geteuid() != 0) return body();
  const passwd* nobody = ::getpwnam("nobody");
  if (nobody == nullptr) return "no user nobody";
  const uid_t uid = nobody->pw_uid;
  const gid_t gid = nobody->pw_gid;
  int fds[2];
  if (::pipe(fds) != 0) return "pipe failed";
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::close(fds[0]);
    std::string result = "could not become nobody";
    if (::setgroups(0, nullptr) == 0 && ::setgid(gid) == 0 && ::setuid(uid) == 0) result = body();
    const ssize_t written = ::write(fds[1], result.data(), result.size());
    ::_exit(written == static_cast<ssize_t>(result.size()) ? 0 : 1);
  }
  ::close(fds[1]);
  std::string result;
  char buffer[512];
  for (ssize_t n; (n = ::read(fds[0], buffer, sizeof buffer)) > 0;)
    result.append(buffer, static_cast<std::size_t>(n));
  ::close(fds[0]);
  int status = 0;
  ::waitpid(pid, &status, 0);
  return result;
}

std::string OpenMessage(const fs::path& path, const StoreOptions& options) {
  auto store = SessionStore::Open(path, options);
  return store ? std::string("(opened)") : store.error().message;
}

// A file with one session and `count` samples of entity 1, closed again.
SessionId MakeStoreWithSamples(const fs::path& path, int count) {
  auto store = SessionStore::Open(path);
  EXPECT_TRUE(store.has_value()) << store.error().message;
  if (!store) return 0;
  const auto id = store->CreateSession(MakeSession("setup"));
  EXPECT_TRUE(id.has_value());
  std::vector<SampleRecord> samples;
  for (int t = 0; t < count; ++t) samples.push_back(MakeSample(*id, 1, static_cast<Tick>(t)));
  EXPECT_TRUE(store->AppendSamples(samples).has_value());
  return *id;
}

// ---------------------------------------------------------------------------------------
// Migration and reopen.

TEST_F(StoreTest, FreshFileIsMigratedAndDataSurvivesReopen) {
  SessionId id = 0;
  {
    auto store = SessionStore::Open(File());
    ASSERT_TRUE(store.has_value()) << store.error().message;
    EXPECT_EQ(store->SchemaVersion(), 3);
    EXPECT_EQ(store->Path(), File());
    auto created = store->CreateSession(MakeSession("first"));
    ASSERT_TRUE(created.has_value()) << created.error().message;
    id = *created;
    ASSERT_TRUE(store->AppendSamples(std::vector{MakeSample(id, 1, 5)}).has_value());
    // Only the database and SQLite's WAL companions appear next to it.
    for (const auto& entry : fs::directory_iterator(dir_))
      EXPECT_THAT(entry.path().filename().string(), ::testing::StartsWith("sortie.db"))
          << entry.path();
  }
  {
    auto store = SessionStore::Open(File());
    ASSERT_TRUE(store.has_value()) << store.error().message;
    EXPECT_EQ(store->SchemaVersion(), 3);
    auto session = store->GetSession(id);
    ASSERT_TRUE(session.has_value()) << session.error().message;
    EXPECT_EQ(session->name, "first");
    EXPECT_EQ(*store->SampleCount(id), 1);
  }
  SQLite::Database raw(File().string(), SQLite::OPEN_READONLY);
  EXPECT_EQ(raw.execAndGet("PRAGMA user_version").getInt(), 3);
  EXPECT_EQ(raw.execAndGet("PRAGMA journal_mode").getString(), "wal");
  for (const char* table :
       {"sessions", "participants", "entities", "events", "samples", "scores", "kills"})
    EXPECT_TRUE(raw.tableExists(table)) << table;
  EXPECT_EQ(
      raw.execAndGet("SELECT count(*) FROM sqlite_master WHERE name = 'samples_by_tick'").getInt(),
      1);
}

TEST_F(StoreTest, ReadOnlyOpenOfAMigratedFileWorks) {
  const SessionId id = MakeStoreWithSamples(File(), 3);
  auto store = SessionStore::Open(File(), ReadOnly());
  ASSERT_TRUE(store.has_value()) << store.error().message;
  EXPECT_EQ(store->SchemaVersion(), 3);
  EXPECT_EQ(*store->SampleCount(id), 3);
  EXPECT_THAT(store->CreateSession(MakeSession("x")).error().message,
              HasSubstr("attempt to write a readonly database"));
}

TEST_F(StoreTest, MovedStoreKeepsItsConnectionAndStatements) {
  auto opened = SessionStore::Open(File());
  ASSERT_TRUE(opened.has_value()) << opened.error().message;
  const auto id = opened->CreateSession(MakeSession("a"));
  ASSERT_TRUE(id.has_value());
  ASSERT_TRUE(opened->AppendSamples(std::vector{MakeSample(*id, 1, 1)}).has_value());
  SessionStore moved = std::move(*opened);
  ASSERT_TRUE(moved.AppendSamples(std::vector{MakeSample(*id, 1, 2)}).has_value());
  EXPECT_EQ(*moved.SampleCount(*id), 2);
}

// ---------------------------------------------------------------------------------------
// Open failures, each with its message.

TEST_F(StoreTest, DirectoryIsNotADatabase) {
  EXPECT_THAT(OpenError(dir_), HasSubstr(dir_.string() + ": is a directory"));
  EXPECT_THAT(OpenError(dir_, ReadOnly()), HasSubstr("is a directory"));
}

TEST_F(StoreTest, MissingFileReadOnlyIsNotCreated) {
  EXPECT_THAT(OpenError(File(), ReadOnly()), HasSubstr(File().string() + ": no such file"));
  EXPECT_FALSE(fs::exists(File()));
}

TEST_F(StoreTest, MissingDirectoryIsNotCreated) {
  const fs::path path = dir_ / "missing" / "sortie.db";
  EXPECT_THAT(OpenError(path), HasSubstr(path.string() + ": directory " +
                                         (dir_ / "missing").string() + " does not exist"));
  EXPECT_FALSE(fs::exists(dir_ / "missing"));
}

TEST_F(StoreTest, RandomBytesAreNotADatabase) {
  WriteBytes(File(), 0, 64 * 1024, 7);
  EXPECT_THAT(OpenError(File()), HasSubstr(File().string() + ": file is not a database"));
  EXPECT_THAT(OpenError(File(), ReadOnly()), HasSubstr("file is not a database"));
}

TEST_F(StoreTest, OverwrittenPagesAreReportedCorrupt) {
  MakeStoreWithSamples(File(), 3000);
  const auto size = static_cast<std::streamoff>(fs::file_size(File()));
  ASSERT_GT(size, 64 * 4096);  // the damage lands well inside, away from the header
  WriteBytes(File(), (size / 2) / 4096 * 4096, 4 * 4096, 11);
  const std::string message = OpenError(File());
  EXPECT_THAT(message, HasSubstr(File().string() + ": "));
  EXPECT_THAT(message, HasSubstr("corrupt"));
  EXPECT_THAT(OpenError(File(), ReadOnly()), HasSubstr("corrupt"));
}

TEST_F(StoreTest, NewerSchemaIsRefused) {
  MakeStoreWithSamples(File(), 1);
  {
    SQLite::Database raw(File().string(), SQLite::OPEN_READWRITE);
    raw.exec("PRAGMA user_version = 4");
  }
  EXPECT_THAT(OpenError(File()), HasSubstr("schema version 4 is newer than this build knows (3)"));
  EXPECT_THAT(OpenError(File(), ReadOnly()),
              HasSubstr("schema version 4 is newer than this build knows (3)"));
}

TEST_F(StoreTest, ForeignOrEmptyDatabaseIsNotASessionStore) {
  {
    SQLite::Database raw(File().string(), SQLite::OPEN_READWRITE | SQLite::OPEN_CREATE);
    raw.exec("CREATE TABLE recipes (name TEXT)");
  }
  EXPECT_THAT(OpenError(File()), HasSubstr("not a Sortie session store"));
  { std::ofstream empty(File("empty.db")); }
  EXPECT_THAT(OpenError(File("empty.db"), ReadOnly()), HasSubstr("not a Sortie session store"));
}

TEST_F(StoreTest, ReadOnlyFileFailsForWriting) {
  MakeStoreWithSamples(File(), 1);
  fs::permissions(dir_, fs::perms::all);  // the file, not the directory, is the problem
  fs::permissions(File(), fs::perms::owner_read | fs::perms::group_read | fs::perms::others_read);
  const std::string message = RunUnprivileged([&] { return OpenMessage(File(), ShortTimeout()); });
  EXPECT_THAT(message, HasSubstr(File().string() + ": "));
  EXPECT_THAT(message, HasSubstr("read-only"));
}

TEST_F(StoreTest, ReadOnlyDirectoryFailsForWriting) {
  MakeStoreWithSamples(File(), 1);
  fs::permissions(File(), fs::perms::all);
  fs::permissions(dir_, fs::perms::owner_read | fs::perms::owner_exec | fs::perms::group_read |
                            fs::perms::group_exec | fs::perms::others_read |
                            fs::perms::others_exec);
  const std::string message = RunUnprivileged([&] { return OpenMessage(File(), ShortTimeout()); });
  EXPECT_THAT(message, HasSubstr(File().string() + ": "));
  EXPECT_THAT(message, HasSubstr("directory " + dir_.string() + " is not writable"));
  // A new file there cannot be created either.
  const std::string fresh =
      RunUnprivileged([&] { return OpenMessage(File("new.db"), ShortTimeout()); });
  EXPECT_THAT(fresh, HasSubstr("is not writable"));
}

TEST_F(StoreTest, WriteLockPastTimeoutFailsWritersButNotReaders) {
  const SessionId id = MakeStoreWithSamples(File(), 2);
  SQLite::Database other(File().string(), SQLite::OPEN_READWRITE);
  other.exec("BEGIN IMMEDIATE");
  other.exec(
      "INSERT INTO events (session_id, tick, type, entity_id, text) VALUES (1, 9, 'x', 0, '')");

  EXPECT_THAT(OpenError(File(), ShortTimeout()),
              HasSubstr(File().string() + ": database is locked"));
  auto reader = SessionStore::Open(File(), ReadOnly());
  ASSERT_TRUE(reader.has_value()) << reader.error().message;
  EXPECT_EQ(*reader->SampleCount(id), 2);
  EXPECT_TRUE(reader->Events(id)->empty());  // not committed yet
  other.exec("COMMIT");
  EXPECT_EQ(reader->Events(id)->size(), 1u);
}

TEST_F(StoreTest, ExclusiveLockPastTimeoutFailsEveryone) {
  MakeStoreWithSamples(File(), 2);
  SQLite::Database other(File().string(), SQLite::OPEN_READWRITE);
  other.exec("PRAGMA locking_mode = EXCLUSIVE");
  other.exec("BEGIN EXCLUSIVE");
  other.exec(
      "INSERT INTO events (session_id, tick, type, entity_id, text) VALUES (1, 9, 'x', 0, '')");
  other.exec("COMMIT");  // exclusive locking mode keeps the lock after the commit

  EXPECT_THAT(OpenError(File(), ShortTimeout()), HasSubstr("database is locked"));
  EXPECT_THAT(OpenError(File(), ReadOnly()), HasSubstr("database is locked"));
}

// ---------------------------------------------------------------------------------------
// Records round trip.

class OpenStoreTest : public StoreTest {
 protected:
  void SetUp() override {
    auto opened = SessionStore::Open(File());
    ASSERT_TRUE(opened.has_value()) << opened.error().message;
    store_ = std::make_unique<SessionStore>(std::move(*opened));
    auto id = store_->CreateSession(MakeSession("range day"));
    ASSERT_TRUE(id.has_value()) << id.error().message;
    session_ = *id;
  }

  std::unique_ptr<SessionStore> store_;
  SessionId session_ = 0;
};

TEST_F(OpenStoreTest, SessionKeepsEveryField) {
  SessionRecord second = MakeSession("night");
  second.state = SessionState::kPaused;
  second.started_utc = "2026-12-12T08:00:00.000Z";
  second.ended_utc = "2026-12-12T09:00:00.500Z";
  second.origin_latitude_deg = -33.9;
  second.origin_longitude_deg = 151.2;
  second.origin_altitude_m = 21.25;
  second.snapshot_rate_hz = 60;
  second.sample_rate_hz = 50;
  second.crash_policy = "remove";
  second.last_tick = 123'456'789'012;
  second.id = 999;  // a chosen id is kept (the server numbers its sessions)
  const auto id = store_->CreateSession(second);
  ASSERT_TRUE(id.has_value()) << id.error().message;
  EXPECT_NE(*id, session_);
  EXPECT_EQ(*id, 999u);
  // ... and a taken one is refused.
  EXPECT_FALSE(store_->CreateSession(second).has_value());

  const auto got = store_->GetSession(*id);
  ASSERT_TRUE(got.has_value()) << got.error().message;
  EXPECT_EQ(got->id, *id);
  EXPECT_EQ(got->name, "night");
  EXPECT_EQ(got->state, SessionState::kPaused);
  EXPECT_EQ(got->created_utc, second.created_utc);
  EXPECT_EQ(got->started_utc, second.started_utc);
  EXPECT_EQ(got->ended_utc, second.ended_utc);
  EXPECT_EQ(got->origin_latitude_deg, -33.9);
  EXPECT_EQ(got->origin_longitude_deg, 151.2);
  EXPECT_EQ(got->origin_altitude_m, 21.25);
  EXPECT_EQ(got->snapshot_rate_hz, 60u);
  EXPECT_EQ(got->sample_rate_hz, 50u);
  EXPECT_EQ(got->crash_policy, "remove");
  EXPECT_EQ(got->last_tick, 123'456'789'012u);

  const auto all = store_->ListSessions();
  ASSERT_TRUE(all.has_value()) << all.error().message;
  ASSERT_EQ(all->size(), 2u);
  EXPECT_EQ((*all)[0].id, session_);
  EXPECT_EQ((*all)[0].name, "range day");
  EXPECT_EQ((*all)[1].id, *id);

  EXPECT_THAT(store_->GetSession(4242).error().message,
              HasSubstr(File().string() + ": no session 4242"));
}

TEST_F(OpenStoreTest, EmptyCreatedTimeIsNow) {
  SessionRecord record = MakeSession("stamped");
  record.created_utc.clear();
  const auto id = store_->CreateSession(record);
  ASSERT_TRUE(id.has_value());
  EXPECT_EQ(store_->GetSession(*id)->created_utc.size(),
            std::string("2026-12-12T07:16:06.123Z").size());
}

TEST_F(OpenStoreTest, StateChangesStampStartAndEndOnce) {
  ASSERT_TRUE(store_->UpdateSessionState(session_, SessionState::kRunning, "T1", 10).has_value());
  ASSERT_TRUE(store_->UpdateSessionState(session_, SessionState::kPaused, "T2", 20).has_value());
  auto s = store_->GetSession(session_);
  EXPECT_EQ(s->state, SessionState::kPaused);
  EXPECT_EQ(s->started_utc, "T1");
  EXPECT_EQ(s->ended_utc, "");
  EXPECT_EQ(s->last_tick, 20u);

  ASSERT_TRUE(store_->UpdateSessionState(session_, SessionState::kRunning, "T3", 30).has_value());
  ASSERT_TRUE(store_->UpdateSessionState(session_, SessionState::kEnded, "T4", 40).has_value());
  s = store_->GetSession(session_);
  EXPECT_EQ(s->state, SessionState::kEnded);
  EXPECT_EQ(s->started_utc, "T1");  // the first start, not the resume
  EXPECT_EQ(s->ended_utc, "T4");
  EXPECT_EQ(s->last_tick, 40u);

  EXPECT_THAT(store_->UpdateSessionState(77, SessionState::kRunning, "T5", 1).error().message,
              HasSubstr(File().string() + ": no session 77"));
}

TEST_F(OpenStoreTest, ParticipantsKeepEveryFieldInJoinOrder) {
  const ParticipantRecord instructor{
      session_, "console-1", "instructor", "", 0, "", "2026-12-12T07:17:00.000Z", 5};
  const ParticipantRecord trainee{
      session_, "station-4", "trainee", "VIPER 1", 3, "f16", "2026-12-12T07:18:00.250Z", 60'250};
  ASSERT_TRUE(store_->AddParticipant(trainee).has_value());
  ASSERT_TRUE(store_->AddParticipant(instructor).has_value());
  const auto got = store_->Participants(session_);
  ASSERT_TRUE(got.has_value()) << got.error().message;
  ASSERT_EQ(got->size(), 2u);
  const ParticipantRecord& p = (*got)[0];
  EXPECT_EQ(p.session_id, session_);
  EXPECT_EQ(p.client_name, "station-4");
  EXPECT_EQ(p.role, "trainee");
  EXPECT_EQ(p.callsign, "VIPER 1");
  EXPECT_EQ(p.entity_id, 3u);
  EXPECT_EQ(p.aircraft_type, "f16");
  EXPECT_EQ(p.joined_utc, "2026-12-12T07:18:00.250Z");
  EXPECT_EQ(p.joined_tick, 60'250u);
  EXPECT_EQ((*got)[1].client_name, "console-1");
  EXPECT_TRUE(store_->Participants(session_ + 1)->empty());
}

TEST_F(OpenStoreTest, EntitiesKeepEveryFieldAndTheirRemoval) {
  ASSERT_TRUE(store_->AddEntity({session_, 7, "aircraft", "f16", "VIPER 2", 1'000, 0}).has_value());
  EntityRecord with_looks{session_, 3, "aircraft", "f16", "VIPER 1", 500, 0};
  with_looks.display_name = "F-16C";
  with_looks.acmi_type = "Air+FixedWing";
  with_looks.effectors = {"elevator_rad", "afterburner_ratio"};
  ASSERT_TRUE(store_->AddEntity(with_looks).has_value());
  ASSERT_TRUE(store_->MarkEntityRemoved(session_, 7, 90'000).has_value());
  const auto got = store_->Entities(session_);
  ASSERT_TRUE(got.has_value()) << got.error().message;
  ASSERT_EQ(got->size(), 2u);
  const EntityRecord& first = (*got)[0];  // ordered by entity id
  EXPECT_EQ(first.session_id, session_);
  EXPECT_EQ(first.entity_id, 3u);
  EXPECT_EQ(first.kind, "aircraft");
  EXPECT_EQ(first.type, "f16");
  EXPECT_EQ(first.callsign, "VIPER 1");
  EXPECT_EQ(first.created_tick, 500u);
  EXPECT_EQ(first.removed_tick, 0u);
  EXPECT_EQ(first.display_name, "F-16C");
  EXPECT_EQ(first.acmi_type, "Air+FixedWing");
  EXPECT_EQ(first.effectors, (std::vector<std::string>{"elevator_rad", "afterburner_ratio"}));
  EXPECT_TRUE((*got)[1].effectors.empty());
  EXPECT_EQ((*got)[1].entity_id, 7u);
  EXPECT_EQ((*got)[1].removed_tick, 90'000u);

  EXPECT_THAT(store_->MarkEntityRemoved(session_, 8, 1).error().message,
              HasSubstr("no entity 8 in session " + std::to_string(session_)));
  EXPECT_THAT(store_->AddEntity({session_, 3, "aircraft", "f16", "again", 1, 0}).error().message,
              HasSubstr("UNIQUE constraint failed"));
}

TEST_F(OpenStoreTest, EventsKeepEveryFieldInTickThenSubmissionOrder) {
  const std::vector<EventRecord> batch = {
      {session_, 200, "crashed", 3, "VIPER 1 hit the ground at 412 kt"},
      {session_, 100, "joined", 3, "VIPER 1"},
      {session_, 200, "respawned", 3, ""},
  };
  ASSERT_TRUE(store_->AppendEvents(batch).has_value());
  ASSERT_TRUE(
      store_->AppendEvents(std::vector<EventRecord>{{session_, 150, "paused", 0, "instructor"}})
          .has_value());
  const auto got = store_->Events(session_);
  ASSERT_TRUE(got.has_value()) << got.error().message;
  ASSERT_EQ(got->size(), 4u);
  EXPECT_EQ((*got)[0].type, "joined");
  EXPECT_EQ((*got)[1].type, "paused");
  EXPECT_EQ((*got)[1].entity_id, 0u);
  EXPECT_EQ((*got)[2].session_id, session_);
  EXPECT_EQ((*got)[2].tick, 200u);
  EXPECT_EQ((*got)[2].type, "crashed");
  EXPECT_EQ((*got)[2].entity_id, 3u);
  EXPECT_EQ((*got)[2].text, "VIPER 1 hit the ground at 412 kt");
  EXPECT_EQ((*got)[3].type, "respawned");
}

TEST_F(OpenStoreTest, UnknownSessionIsRefusedByForeignKeys) {
  EXPECT_THAT(store_->AddParticipant({4242, "x", "observer", "", 0, "", "T", 0}).error().message,
              HasSubstr("FOREIGN KEY constraint failed"));
  EXPECT_THAT(store_->AppendSamples(std::vector{MakeSample(4242, 1, 1)}).error().message,
              HasSubstr("FOREIGN KEY constraint failed"));
}

TEST_F(OpenStoreTest, SampleKeepsNanAndInfinityButNotNegativeZero) {
  SampleRecord odd = MakeSample(session_, 2, 8);
  odd.alpha_rad = std::numeric_limits<double>::quiet_NaN();
  odd.mach = std::numeric_limits<double>::infinity();
  odd.nz_g = -0.0;
  odd.flags = 0xffff'ffffu;
  odd.health = 0;
  ASSERT_TRUE(store_->AppendSamples(std::vector{odd}).has_value());
  const auto got = ReadAllSamples(*store_, session_);
  ASSERT_EQ(got.size(), 1u);
  ExpectSameSample(got[0], odd);
  // SQLite keeps an integral REAL as an integer, so the sign of zero does not survive.
  EXPECT_FALSE(std::signbit(got[0].nz_g));
}

TEST_F(OpenStoreTest, HundredThousandSamplesStreamInTickThenEntityOrder) {
  constexpr int kEntities = 10;
  constexpr int kTicks = 10'000;
  constexpr int kBatch = 1'000;
  // Entity-major batches, so the stored order differs from the streamed one.
  std::vector<SampleRecord> batch;
  for (int e = 1; e <= kEntities; ++e) {
    for (int t = 0; t < kTicks; t += kBatch) {
      batch.clear();
      for (int i = 0; i < kBatch; ++i)
        batch.push_back(
            MakeSample(session_, static_cast<EntityId>(e), static_cast<Tick>((t + i) * 20)));
      const auto appended = store_->AppendSamples(batch);
      ASSERT_TRUE(appended.has_value()) << appended.error().message;
    }
  }
  EXPECT_EQ(*store_->SampleCount(session_), kEntities * kTicks);
  EXPECT_EQ(*store_->LastSampleTick(session_), static_cast<Tick>((kTicks - 1) * 20));

  std::int64_t visited = 0;
  int mismatches = 0;
  const auto streamed = store_->ForEachSample(session_, [&](const SampleRecord& s) {
    const Tick tick = static_cast<Tick>(visited / kEntities * 20);
    const auto entity = static_cast<EntityId>(visited % kEntities + 1);
    ++visited;
    const SampleRecord want = MakeSample(session_, entity, tick);
    if (s.tick != want.tick || s.entity_id != want.entity_id || s.flags != want.flags ||
        s.health != want.health) {
      ++mismatches;
    } else {
      for (auto field : kReals) mismatches += s.*field == want.*field ? 0 : 1;
    }
    if (mismatches == 1) ExpectSameSample(s, want);  // say which, once
    return true;
  });
  ASSERT_TRUE(streamed.has_value()) << streamed.error().message;
  EXPECT_EQ(visited, kEntities * kTicks);
  EXPECT_EQ(mismatches, 0);

  int seen = 0;
  const auto stopped =
      store_->ForEachSample(session_, [&](const SampleRecord&) { return ++seen < 10; });
  ASSERT_TRUE(stopped.has_value()) << stopped.error().message;
  EXPECT_EQ(seen, 10);

  // Streaming walks the index; a sort would hold every row in memory.
  const auto plan = store_->ForEachSamplePlanForTest();
  ASSERT_TRUE(plan.has_value()) << plan.error().message;
  EXPECT_THAT(*plan, HasSubstr("samples_by_tick"));
  EXPECT_THAT(*plan, Not(HasSubstr("TEMP B-TREE")));
}

TEST_F(OpenStoreTest, VisitorMayReadTheStore) {
  ASSERT_TRUE(
      store_->AppendSamples(std::vector{MakeSample(session_, 1, 1), MakeSample(session_, 1, 2)})
          .has_value());
  int visits = 0;
  const auto streamed = store_->ForEachSample(session_, [&](const SampleRecord&) {
    ++visits;
    return store_->SampleCount(session_).value_or(-1) == 2;
  });
  ASSERT_TRUE(streamed.has_value()) << streamed.error().message;
  EXPECT_EQ(visits, 2);
}

TEST_F(OpenStoreTest, FailedBatchLeavesNothingBehind) {
  std::vector<SampleRecord> batch;
  for (int t = 0; t < 100; ++t) batch.push_back(MakeSample(session_, 1, static_cast<Tick>(t)));
  batch.push_back(MakeSample(session_, 1, 50));  // the same key again, last
  EXPECT_THAT(
      store_->AppendSamples(batch).error().message,
      HasSubstr("UNIQUE constraint failed: samples.session_id, samples.entity_id, samples.tick"));
  EXPECT_EQ(*store_->SampleCount(session_), 0);
  batch.pop_back();
  ASSERT_TRUE(
      store_->AppendSamples(batch).has_value());  // the statement is reusable after the failure
  EXPECT_EQ(*store_->SampleCount(session_), 100);
}

TEST_F(OpenStoreTest, FullFileFailsTheBatchUntilThereIsRoom) {
  ASSERT_TRUE(store_->LimitSizeForTest(4).has_value());
  std::vector<SampleRecord> batch;
  for (int t = 0; t < 5'000; ++t) batch.push_back(MakeSample(session_, 1, static_cast<Tick>(t)));
  const auto full = store_->AppendSamples(batch);
  ASSERT_FALSE(full.has_value());
  EXPECT_THAT(full.error().message, HasSubstr(File().string() + ": database or disk is full"));
  EXPECT_THAT(full.error().message, HasSubstr("appending 5000 samples"));
  EXPECT_EQ(*store_->SampleCount(session_), 0);

  ASSERT_TRUE(store_->LimitSizeForTest(100'000).has_value());
  const auto appended = store_->AppendSamples(batch);
  ASSERT_TRUE(appended.has_value()) << appended.error().message;
  EXPECT_EQ(*store_->SampleCount(session_), 5'000);
}

TEST_F(OpenStoreTest, InjectedFailuresStartAfterNWritesUntilCleared) {
  store_->FailWritesAfterForTest(2);
  EXPECT_TRUE(store_->AppendSamples(std::vector{MakeSample(session_, 1, 1)}).has_value());
  EXPECT_TRUE(store_->AddEntity({session_, 1, "aircraft", "f16", "VIPER 1", 0, 0}).has_value());
  for (int i = 0; i < 3; ++i) {
    const auto failed = store_->AppendSamples(std::vector{MakeSample(session_, 1, 2)});
    ASSERT_FALSE(failed.has_value());
    EXPECT_THAT(failed.error().message, HasSubstr(File().string() + ": injected write failure"));
  }
  EXPECT_FALSE(store_->UpdateSessionState(session_, SessionState::kRunning, "T", 1).has_value());
  EXPECT_TRUE(store_->GetSession(session_).has_value());  // reads are unaffected
  EXPECT_EQ(*store_->SampleCount(session_), 1);           // nothing of the failed calls stayed
  EXPECT_EQ(store_->GetSession(session_)->state, SessionState::kCreated);

  store_->ClearWriteFailuresForTest();
  EXPECT_TRUE(store_->AppendSamples(std::vector{MakeSample(session_, 1, 2)}).has_value());
  EXPECT_EQ(*store_->SampleCount(session_), 2);
}

TEST_F(OpenStoreTest, UnfinishedSessionsAreMarkedAborted) {
  // session_ stays created; add one in every other state.
  SessionId by_state[5] = {session_, 0, 0, 0, 0};
  for (int s = 1; s < 5; ++s) {
    SessionRecord record = MakeSession("state " + std::to_string(s));
    record.state = static_cast<SessionState>(s);
    if (record.state == SessionState::kEnded || record.state == SessionState::kAborted)
      record.ended_utc = "EARLIER";
    record.last_tick = 100;
    by_state[s] = *store_->CreateSession(record);
  }
  const SessionId running = by_state[static_cast<int>(SessionState::kRunning)];
  // The dead server recorded further than it last wrote into the session row.
  ASSERT_TRUE(store_->AppendSamples(std::vector{MakeSample(running, 1, 480)}).has_value());
  ASSERT_TRUE(
      store_->AppendEvents(std::vector<EventRecord>{{running, 500, "crashed", 1, ""}}).has_value());

  const auto marked = store_->MarkUnfinishedSessionsAborted("NOW");
  ASSERT_TRUE(marked.has_value()) << marked.error().message;
  EXPECT_EQ(*marked, 3);
  for (int s = 0; s < 5; ++s) {
    const auto got = store_->GetSession(by_state[s]);
    const bool was_finished = s >= static_cast<int>(SessionState::kEnded);
    EXPECT_EQ(got->state, was_finished ? static_cast<SessionState>(s) : SessionState::kAborted)
        << s;
    EXPECT_EQ(got->ended_utc, was_finished ? "EARLIER" : "NOW") << s;
  }
  EXPECT_EQ(store_->GetSession(running)->last_tick, 500u);
  EXPECT_EQ(*store_->MarkUnfinishedSessionsAborted("LATER"), 0);
}

TEST_F(OpenStoreTest, ReaderOpensAndReadsWhileAnotherConnectionWrites) {
  ASSERT_TRUE(store_->AppendSamples(std::vector{MakeSample(session_, 1, 1)}).has_value());
  // A second writer holds the write lock with uncommitted samples.
  SQLite::Database other(File().string(), SQLite::OPEN_READWRITE);
  other.exec("BEGIN IMMEDIATE");
  other.exec("INSERT INTO samples (session_id, entity_id, tick, health, flags) VALUES (" +
             std::to_string(session_) + ", 9, 9, 0, 0)");

  auto reader = SessionStore::Open(File(), ReadOnly());
  ASSERT_TRUE(reader.has_value()) << reader.error().message;
  EXPECT_EQ(*reader->SampleCount(session_), 1);
  EXPECT_EQ(ReadAllSamples(*reader, session_).size(), 1u);
  other.exec("COMMIT");
  EXPECT_EQ(*reader->SampleCount(session_), 2);
  // The unset reals of that row are NULL, read as NaN.
  EXPECT_TRUE(std::isnan(ReadAllSamples(*reader, session_).back().north_m));

  // And while the store's own connection keeps writing.
  ASSERT_TRUE(store_->AppendSamples(std::vector{MakeSample(session_, 1, 2)}).has_value());
  EXPECT_EQ(*reader->SampleCount(session_), 3);
}

}  // namespace
}  // namespace sortie::db
