// Gunnery in the session store (schema migration 2): the events' new optional fields
// round trip exactly (NaN and empty as documented in records.h), SaveScores replaces a
// session's scores and kills all or nothing, the score_summary view, and a file written
// by schema version 1 migrates with its rows intact. Real SQLite files in a per-test
// temporary directory.
#include <SQLiteCpp/Database.h>
#include <SQLiteCpp/Statement.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "db/store.h"

namespace sortie::db {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

// Schema version 1 exactly as released (db/store.cc, kMigrations[0]): a copy, so this
// fixture stays what version-1 builds wrote even if someone edits the original.
constexpr const char* kVersion1Schema = R"sql(
CREATE TABLE sessions (
  id                   INTEGER PRIMARY KEY,
  name                 TEXT    NOT NULL,
  state                TEXT    NOT NULL
                       CHECK (state IN ('created', 'running', 'paused', 'ended', 'aborted')),
  created_utc          TEXT    NOT NULL,
  started_utc          TEXT    NOT NULL DEFAULT '',
  ended_utc            TEXT    NOT NULL DEFAULT '',
  origin_latitude_deg  REAL    NOT NULL,
  origin_longitude_deg REAL    NOT NULL,
  origin_altitude_m    REAL    NOT NULL,
  snapshot_rate_hz     INTEGER NOT NULL,
  sample_rate_hz       INTEGER NOT NULL,
  crash_policy         TEXT    NOT NULL,
  last_tick            INTEGER NOT NULL DEFAULT 0
);

-- id keeps the order in which clients joined.
CREATE TABLE participants (
  id            INTEGER PRIMARY KEY,
  session_id    INTEGER NOT NULL REFERENCES sessions (id),
  client_name   TEXT    NOT NULL,
  role          TEXT    NOT NULL,
  callsign      TEXT    NOT NULL,
  entity_id     INTEGER NOT NULL,
  aircraft_type TEXT    NOT NULL,
  joined_utc    TEXT    NOT NULL,
  joined_tick   INTEGER NOT NULL
);
CREATE INDEX participants_by_session ON participants (session_id);

CREATE TABLE entities (
  session_id   INTEGER NOT NULL REFERENCES sessions (id),
  entity_id    INTEGER NOT NULL,
  kind         TEXT    NOT NULL,
  type         TEXT    NOT NULL,
  callsign     TEXT    NOT NULL,
  created_tick INTEGER NOT NULL,
  removed_tick INTEGER NOT NULL DEFAULT 0,
  PRIMARY KEY (session_id, entity_id)
) WITHOUT ROWID;

-- id keeps submission order among events of the same tick. entity_id 0 means none, so
-- it is not a foreign key.
CREATE TABLE events (
  id         INTEGER PRIMARY KEY,
  session_id INTEGER NOT NULL REFERENCES sessions (id),
  tick       INTEGER NOT NULL,
  type       TEXT    NOT NULL,
  entity_id  INTEGER NOT NULL,
  text       TEXT    NOT NULL
);
CREATE INDEX events_by_session_tick ON events (session_id, tick);

-- One row per aircraft per recorded tick, SI. The real columns may hold NULL because
-- SQLite stores a NaN as NULL; refusing it would make the recorder retry one bad sample
-- forever. Samples reference their session, not their entity, so a sample never waits
-- on the order in which two connections commit.
CREATE TABLE samples (
  session_id    INTEGER NOT NULL REFERENCES sessions (id),
  entity_id     INTEGER NOT NULL,
  tick          INTEGER NOT NULL,
  north_m       REAL, east_m REAL, down_m REAL,
  latitude_deg  REAL, longitude_deg REAL, altitude_m REAL,
  qw            REAL, qx REAL, qy REAL, qz REAL,
  roll_rad      REAL, pitch_rad REAL, yaw_rad REAL,
  v_north_mps   REAL, v_east_mps REAL, v_down_mps REAL,
  airspeed_mps  REAL, alpha_rad REAL, beta_rad REAL, mach REAL,
  p_radps       REAL, q_radps REAL, r_radps REAL,
  elevator_rad  REAL, aileron_rad REAL, rudder_rad REAL,
  throttle      REAL, power_percent REAL,
  nz_g          REAL,
  health        INTEGER NOT NULL,
  flags         INTEGER NOT NULL,
  PRIMARY KEY (session_id, entity_id, tick)
) WITHOUT ROWID;
-- ForEachSample's order (and max(tick) per session), so streaming never sorts.
CREATE INDEX samples_by_tick ON samples (session_id, tick, entity_id);
)sql";

// A fresh directory per test under ::testing::TempDir(), removed afterwards, with an open
// store holding one session.
class ScoresTest : public ::testing::Test {
 protected:
  ScoresTest() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::path(::testing::TempDir()) /
           ("sortie_scores_" + std::string(info->name()) + "_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  ~ScoresTest() override {
    store_.reset();
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }

  void SetUp() override {
    auto opened = SessionStore::Open(File());
    ASSERT_TRUE(opened.has_value()) << opened.error().message;
    store_ = std::make_unique<SessionStore>(std::move(*opened));
    session_ = CreateSession("gunnery");
  }

  fs::path File(const std::string& name = "sortie.db") const { return dir_ / name; }

  SessionId CreateSession(const std::string& name) {
    SessionRecord record;
    record.name = name;
    record.crash_policy = "respawn";
    const auto id = store_->CreateSession(record);
    EXPECT_TRUE(id.has_value()) << id.error().message;
    return id.value_or(0);
  }

  std::vector<ScoreRecord> StoredScores(SessionId session) const {
    const auto scores = store_->Scores(session);
    EXPECT_TRUE(scores.has_value()) << scores.error().message;
    return scores.value_or(std::vector<ScoreRecord>{});
  }

  fs::path dir_;
  std::unique_ptr<SessionStore> store_;
  SessionId session_ = 0;
};

// Exact equality, except that NaN equals NaN.
bool SameReal(double a, double b) { return (std::isnan(a) && std::isnan(b)) || a == b; }

void ExpectSameXyz(const std::optional<Xyz>& got, const std::optional<Xyz>& want, const char* what) {
  ASSERT_EQ(got.has_value(), want.has_value()) << what;
  if (!want) return;
  EXPECT_TRUE(SameReal(got->x, want->x)) << what << ".x: " << got->x << " vs " << want->x;
  EXPECT_TRUE(SameReal(got->y, want->y)) << what << ".y: " << got->y << " vs " << want->y;
  EXPECT_TRUE(SameReal(got->z, want->z)) << what << ".z: " << got->z << " vs " << want->z;
}

void ExpectSameEvent(const EventRecord& got, const EventRecord& want) {
  EXPECT_EQ(got.session_id, want.session_id);
  EXPECT_EQ(got.tick, want.tick);
  EXPECT_EQ(got.type, want.type);
  EXPECT_EQ(got.entity_id, want.entity_id);
  EXPECT_EQ(got.text, want.text);
  EXPECT_EQ(got.other_entity_id, want.other_entity_id);
  EXPECT_EQ(got.round_id, want.round_id);
  ExpectSameXyz(got.position_ned_m, want.position_ned_m, "position_ned_m");
  ExpectSameXyz(got.velocity_ned_mps, want.velocity_ned_mps, "velocity_ned_mps");
  ExpectSameXyz(got.point_local_m, want.point_local_m, "point_local_m");
}

void ExpectSameScore(const ScoreRecord& got, const ScoreRecord& want) {
  EXPECT_EQ(got.session_id, want.session_id);
  EXPECT_EQ(got.entity_id, want.entity_id);
  EXPECT_EQ(got.callsign, want.callsign);
  EXPECT_EQ(got.rounds_fired, want.rounds_fired);
  EXPECT_EQ(got.hits, want.hits);
  EXPECT_EQ(got.targets_destroyed, want.targets_destroyed);
  EXPECT_EQ(got.first_round_tick, want.first_round_tick);
  ASSERT_EQ(got.kills.size(), want.kills.size()) << "entity " << want.entity_id;
  for (std::size_t i = 0; i < want.kills.size(); ++i) {
    EXPECT_EQ(got.kills[i].target_id, want.kills[i].target_id) << "kill " << i;
    EXPECT_EQ(got.kills[i].tick, want.kills[i].tick) << "kill " << i;
  }
}

EventRecord RoundFired(SessionId session, Tick tick, EntityId shooter, std::uint32_t round) {
  EventRecord e{session, tick, "round_fired", shooter, ""};
  e.round_id = round;
  e.position_ned_m = Xyz{1000.0 + static_cast<double>(tick) * 0.25, -250.125, -3048.0};
  e.velocity_ned_mps = Xyz{1030.5, 2.0 / 3.0, -0.1};
  return e;
}

ScoreRecord MakeScore(SessionId session, EntityId entity, const std::string& callsign,
                      std::uint32_t fired, std::uint32_t hits, Tick first_round,
                      std::vector<KillRecord> kills) {
  ScoreRecord score;
  score.session_id = session;
  score.entity_id = entity;
  score.callsign = callsign;
  score.rounds_fired = fired;
  score.hits = hits;
  score.targets_destroyed = static_cast<std::uint32_t>(kills.size());
  score.first_round_tick = first_round;
  score.kills = std::move(kills);
  return score;
}

// ---------------------------------------------------------------------------------------
// Events' gunnery fields.

TEST_F(ScoresTest, EventsKeepTheirGunneryFieldsExactly) {
  EventRecord hit{session_, 12'345, "hit", 9, "truck 9 hit by VIPER 1"};
  hit.other_entity_id = 3;
  hit.round_id = 0xffff'fffeu;
  hit.position_ned_m = Xyz{0.1, -1.0 / 3.0, std::numeric_limits<double>::denorm_min()};
  hit.velocity_ned_mps = Xyz{std::numeric_limits<double>::max(), -1e-300,
                             std::numeric_limits<double>::infinity()};
  hit.point_local_m = Xyz{-std::numeric_limits<double>::infinity(), 123456.789012345678, 3.0};
  const EventRecord plain{session_, 12'345, "joined", 3, "VIPER 1"};  // none of them
  EventRecord destroyed{session_, 12'400, "destroyed", 9, ""};
  destroyed.other_entity_id = 3;  // a shooter, but no round or point
  const std::vector<EventRecord> batch = {hit, plain, destroyed, RoundFired(session_, 12'000, 3, 1)};
  ASSERT_TRUE(store_->AppendEvents(batch).has_value());

  const auto got = store_->Events(session_);
  ASSERT_TRUE(got.has_value()) << got.error().message;
  ASSERT_EQ(got->size(), 4u);
  ExpectSameEvent((*got)[0], batch[3]);  // tick order, then submission order
  ExpectSameEvent((*got)[1], hit);
  ExpectSameEvent((*got)[2], plain);
  ExpectSameEvent((*got)[3], destroyed);
  EXPECT_FALSE((*got)[2].position_ned_m.has_value());
  EXPECT_FALSE((*got)[3].point_local_m.has_value());
}

TEST_F(ScoresTest, EmptyOptionalsAndZeroIdsAreStoredAsNull) {
  EventRecord partial{session_, 5, "round_impact", 3, ""};
  partial.round_id = 17;
  partial.position_ned_m = Xyz{1.5, 2.5, 0.0};
  ASSERT_TRUE(store_->AppendEvents(std::vector{partial}).has_value());
  SQLite::Database raw(File().string(), SQLite::OPEN_READONLY);
  SQLite::Statement row(raw, R"sql(
    SELECT other_entity_id IS NULL, round_id, position_down_m, velocity_north_mps IS NULL,
           velocity_down_mps IS NULL, local_x_m IS NULL, local_z_m IS NULL
    FROM events)sql");
  ASSERT_TRUE(row.executeStep());
  EXPECT_EQ(row.getColumn(0).getInt(), 1);
  EXPECT_EQ(row.getColumn(1).getInt(), 17);
  EXPECT_EQ(row.getColumn(2).getDouble(), 0.0);
  for (int i = 3; i < 7; ++i) EXPECT_EQ(row.getColumn(i).getInt(), 1) << i;
}

TEST_F(ScoresTest, NanComponentsComeBackAsNanAndAllNanAsEmpty) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EventRecord odd{session_, 7, "hit", 9, ""};
  odd.position_ned_m = Xyz{nan, 1.5, -2.0};  // one NaN: the value stays, with its NaN
  odd.velocity_ned_mps = Xyz{nan, nan, nan};  // all NaN: stored as three NULLs, read as empty
  odd.point_local_m = Xyz{-0.0, 0.0, -7.0};   // -0.0 comes back as +0.0
  ASSERT_TRUE(store_->AppendEvents(std::vector{odd}).has_value());
  const auto got = store_->Events(session_);
  ASSERT_TRUE(got.has_value()) << got.error().message;
  ASSERT_EQ(got->size(), 1u);
  const EventRecord& e = (*got)[0];
  ASSERT_TRUE(e.position_ned_m.has_value());
  EXPECT_TRUE(std::isnan(e.position_ned_m->x));
  EXPECT_EQ(e.position_ned_m->y, 1.5);
  EXPECT_EQ(e.position_ned_m->z, -2.0);
  EXPECT_FALSE(e.velocity_ned_mps.has_value());
  ASSERT_TRUE(e.point_local_m.has_value());
  EXPECT_EQ(e.point_local_m->x, 0.0);
  EXPECT_FALSE(std::signbit(e.point_local_m->x));
  EXPECT_EQ(e.point_local_m->z, -7.0);
}

TEST_F(ScoresTest, TenThousandRoundsInOneBatch) {
  // 100 s of one aircraft firing at 100 rounds a second, in one transaction.
  std::vector<EventRecord> batch;
  for (std::uint32_t r = 1; r <= 10'000; ++r)
    batch.push_back(RoundFired(session_, Tick{r} * 10, 3, r));
  ASSERT_TRUE(store_->AppendEvents(batch).has_value());
  const auto got = store_->Events(session_);
  ASSERT_TRUE(got.has_value()) << got.error().message;
  ASSERT_EQ(got->size(), batch.size());
  int mismatches = 0;
  for (std::size_t i = 0; i < batch.size(); ++i) {
    const EventRecord& e = (*got)[i];
    if (e.round_id != batch[i].round_id || e.tick != batch[i].tick ||
        e.position_ned_m->x != batch[i].position_ned_m->x ||
        e.velocity_ned_mps->y != batch[i].velocity_ned_mps->y)
      ++mismatches;
  }
  EXPECT_EQ(mismatches, 0);
}

// ---------------------------------------------------------------------------------------
// Scores.

TEST_F(ScoresTest, ScoresComeBackByEntityWithKillsInTickOrder) {
  const std::vector<ScoreRecord> scores = {
      MakeScore(session_, 7, "VIPER 2", 412, 37, 61'250, {{21, 90'000}}),
      // Kills out of order; the two at the same tick keep the order saved.
      MakeScore(session_, 3, "VIPER 1", 1'250, 101, 60'001,
                {{14, 80'500}, {11, 70'000}, {12, 80'500}}),
      MakeScore(session_, 5, "VIPER 3", 0, 0, 0, {}),  // never fired
  };
  ASSERT_TRUE(store_->SaveScores(session_, scores).has_value());
  const auto got = StoredScores(session_);
  ASSERT_EQ(got.size(), 3u);
  ExpectSameScore(got[0], MakeScore(session_, 3, "VIPER 1", 1'250, 101, 60'001,
                                    {{11, 70'000}, {14, 80'500}, {12, 80'500}}));
  ExpectSameScore(got[1], scores[2]);
  ExpectSameScore(got[2], scores[0]);
  EXPECT_TRUE(StoredScores(session_ + 1).empty());  // unknown: none saved
}

TEST_F(ScoresTest, ExtremeValuesSurvive) {
  ScoreRecord big = MakeScore(session_, 0xffff'ffffu, "", 0xffff'ffffu, 0xffff'fffeu,
                              0xffff'ffff'ffffu, {{0xffff'ffffu, 0xffff'ffff'ffffu}});
  big.targets_destroyed = 0xffff'ffffu;
  ASSERT_TRUE(store_->SaveScores(session_, std::vector{big}).has_value());
  const auto got = StoredScores(session_);
  ASSERT_EQ(got.size(), 1u);
  ExpectSameScore(got[0], big);
}

TEST_F(ScoresTest, SavingAgainReplacesScoresAndKillsOfThatSessionOnly) {
  const SessionId other = CreateSession("other");
  ASSERT_TRUE(store_
                  ->SaveScores(session_, std::vector{MakeScore(session_, 3, "VIPER 1", 10, 2, 5,
                                                               {{11, 50}, {12, 60}}),
                                                     MakeScore(session_, 4, "VIPER 2", 8, 1, 6,
                                                               {{13, 70}})})
                  .has_value());
  const ScoreRecord others = MakeScore(other, 3, "COBRA 1", 5, 5, 1, {{11, 40}});
  ASSERT_TRUE(store_->SaveScores(other, std::vector{others}).has_value());

  // Fewer shooters, different kills: nothing of the first save stays.
  const ScoreRecord again = MakeScore(session_, 4, "VIPER 2", 20, 3, 6, {{12, 90}});
  ASSERT_TRUE(store_->SaveScores(session_, std::vector{again}).has_value());
  auto got = StoredScores(session_);
  ASSERT_EQ(got.size(), 1u);
  ExpectSameScore(got[0], again);
  got = StoredScores(other);
  ASSERT_EQ(got.size(), 1u);
  ExpectSameScore(got[0], others);

  // An empty list clears them.
  ASSERT_TRUE(store_->SaveScores(session_, {}).has_value());
  EXPECT_TRUE(StoredScores(session_).empty());
  EXPECT_EQ(StoredScores(other).size(), 1u);
  SQLite::Database raw(File().string(), SQLite::OPEN_READONLY);
  EXPECT_EQ(raw.execAndGet("SELECT count(*) FROM kills WHERE session_id = " +
                           std::to_string(session_))
                .getInt(),
            0);
}

TEST_F(ScoresTest, UnknownSessionIsAnError) {
  for (const auto& scores :
       {std::vector<ScoreRecord>{}, std::vector{MakeScore(4242, 3, "VIPER 1", 1, 0, 5, {})}}) {
    const auto saved = store_->SaveScores(4242, scores);
    ASSERT_FALSE(saved.has_value());
    EXPECT_THAT(saved.error().message, HasSubstr(File().string() + ": no session 4242"));
    EXPECT_THAT(saved.error().message, HasSubstr("saving"));
  }
  EXPECT_TRUE(StoredScores(4242).empty());
}

TEST_F(ScoresTest, ABadScoreFailsTheWholeSaveAndKeepsThePreviousOne) {
  const ScoreRecord first = MakeScore(session_, 3, "VIPER 1", 10, 2, 5, {{11, 50}});
  ASSERT_TRUE(store_->SaveScores(session_, std::vector{first}).has_value());

  const ScoreRecord good = MakeScore(session_, 3, "VIPER 1", 20, 4, 5, {{11, 50}, {12, 80}});
  const auto duplicate =
      store_->SaveScores(session_, std::vector{good, MakeScore(session_, 3, "AGAIN", 1, 1, 1, {})});
  ASSERT_FALSE(duplicate.has_value());
  EXPECT_THAT(duplicate.error().message,
              HasSubstr("UNIQUE constraint failed: scores.session_id, scores.entity_id"));
  const auto elsewhere =
      store_->SaveScores(session_, std::vector{good, MakeScore(session_ + 1, 4, "X", 1, 1, 1, {})});
  ASSERT_FALSE(elsewhere.has_value());
  EXPECT_THAT(elsewhere.error().message,
              HasSubstr("the score of entity 4 names session " + std::to_string(session_ + 1)));

  const auto got = StoredScores(session_);
  ASSERT_EQ(got.size(), 1u);
  ExpectSameScore(got[0], first);
}

TEST_F(ScoresTest, InjectedWriteFailureLeavesThePreviousScoresIntact) {
  const ScoreRecord first = MakeScore(session_, 3, "VIPER 1", 10, 2, 5, {{11, 50}});
  ASSERT_TRUE(store_->SaveScores(session_, std::vector{first}).has_value());

  store_->FailWritesAfterForTest(0);
  const auto failed = store_->SaveScores(
      session_, std::vector{MakeScore(session_, 4, "VIPER 2", 20, 3, 6, {{12, 90}})});
  ASSERT_FALSE(failed.has_value());
  EXPECT_THAT(failed.error().message, HasSubstr(File().string() + ": injected write failure"));
  auto got = StoredScores(session_);  // reads are unaffected
  ASSERT_EQ(got.size(), 1u);
  ExpectSameScore(got[0], first);

  // The hook counts SaveScores like any other write.
  store_->ClearWriteFailuresForTest();
  store_->FailWritesAfterForTest(1);
  const ScoreRecord second = MakeScore(session_, 4, "VIPER 2", 20, 3, 6, {{12, 90}});
  ASSERT_TRUE(store_->SaveScores(session_, std::vector{second}).has_value());
  EXPECT_FALSE(store_->SaveScores(session_, {}).has_value());
  got = StoredScores(session_);
  ASSERT_EQ(got.size(), 1u);
  ExpectSameScore(got[0], second);
}

TEST_F(ScoresTest, ScoreSummaryGivesAccuracyAndSecondsToFirstKill) {
  ASSERT_TRUE(store_
                  ->SaveScores(session_,
                               std::vector{MakeScore(session_, 3, "VIPER 1", 400, 100, 60'000,
                                                     {{12, 75'500}, {11, 72'250}}),
                                           MakeScore(session_, 4, "VIPER 2", 50, 0, 61'000, {}),
                                           MakeScore(session_, 5, "VIPER 3", 0, 0, 0, {})})
                  .has_value());
  SQLite::Database raw(File().string(), SQLite::OPEN_READONLY);
  SQLite::Statement row(raw, R"sql(
    SELECT entity_id, callsign, accuracy, seconds_to_first_kill FROM score_summary
    WHERE session_id = ? ORDER BY entity_id)sql");
  row.bind(1, session_);
  ASSERT_TRUE(row.executeStep());
  EXPECT_EQ(row.getColumn(1).getString(), "VIPER 1");
  EXPECT_EQ(row.getColumn(2).getDouble(), 0.25);
  EXPECT_EQ(row.getColumn(3).getDouble(), 12.25);
  ASSERT_TRUE(row.executeStep());
  EXPECT_EQ(row.getColumn(2).getDouble(), 0.0);
  EXPECT_TRUE(row.getColumn(3).isNull());  // no kill
  ASSERT_TRUE(row.executeStep());
  EXPECT_TRUE(row.getColumn(2).isNull());  // never fired
  EXPECT_TRUE(row.getColumn(3).isNull());
  EXPECT_FALSE(row.executeStep());
}

TEST_F(ScoresTest, ReadOnlyStoreReadsScores) {
  const ScoreRecord score = MakeScore(session_, 3, "VIPER 1", 10, 2, 5, {{11, 50}});
  ASSERT_TRUE(store_->SaveScores(session_, std::vector{score}).has_value());
  StoreOptions read_only;
  read_only.read_only = true;
  auto reader = SessionStore::Open(File(), read_only);
  ASSERT_TRUE(reader.has_value()) << reader.error().message;
  const auto got = reader->Scores(session_);
  ASSERT_TRUE(got.has_value()) << got.error().message;
  ASSERT_EQ(got->size(), 1u);
  ExpectSameScore((*got)[0], score);
  EXPECT_THAT(reader->SaveScores(session_, {}).error().message,
              HasSubstr("attempt to write a readonly database"));
}

// ---------------------------------------------------------------------------------------
// Migration from schema version 1.

// A file as a version-1 build left it: the released schema, WAL, and one session with a
// participant, an entity, two events and two samples.
void WriteVersionOneFile(const fs::path& path) {
  SQLite::Database raw(path.string(), SQLite::OPEN_READWRITE | SQLite::OPEN_CREATE);
  raw.exec("PRAGMA journal_mode = WAL");
  raw.exec("BEGIN");
  raw.exec(kVersion1Schema);
  raw.exec("PRAGMA user_version = 1");
  raw.exec(R"sql(
    INSERT INTO sessions (id, name, state, created_utc, started_utc, ended_utc,
                          origin_latitude_deg, origin_longitude_deg, origin_altitude_m,
                          snapshot_rate_hz, sample_rate_hz, crash_policy, last_tick)
    VALUES (5, 'old range day', 'ended', '2026-01-02T03:04:05.678Z', '2026-01-02T03:05:00.000Z',
            '2026-01-02T04:00:00.000Z', 36.2358, -115.0342, 570.5, 30, 25, 'respawn', 90000);
    INSERT INTO participants (session_id, client_name, role, callsign, entity_id,
                              aircraft_type, joined_utc, joined_tick)
    VALUES (5, 'station-1', 'trainee', 'VIPER 1', 1, 'f16', '2026-01-02T03:05:01.000Z', 1000);
    INSERT INTO entities (session_id, entity_id, kind, type, callsign, created_tick,
                          removed_tick)
    VALUES (5, 1, 'aircraft', 'f16', 'VIPER 1', 1000, 0), (5, 2, 'target', 'truck', 'truck-2', 1000, 0);
    INSERT INTO events (session_id, tick, type, entity_id, text)
    VALUES (5, 1000, 'joined', 1, 'VIPER 1'), (5, 80000, 'crashed', 1, 'at 412 kt');
    INSERT INTO samples (session_id, entity_id, tick, north_m, east_m, down_m, qw, elevator_rad, aileron_rad,
                         rudder_rad, throttle, power_percent, health, flags)
    VALUES (5, 1, 1000, 10.5, -20.25, -3048.0, 1.0, -0.05, 0.01, 0.002, 0.8, 75.0, 100, 1),
           (5, 1, 1020, 11.5, -20.0, -3047.5, 1.0, -0.06, 0.02, 0.003, 0.8, 20.0, 99, 1);
  )sql");
  raw.exec("COMMIT");
}

TEST_F(ScoresTest, VersionOneFileMigratesAndKeepsItsRows) {
  const fs::path old_file = File("v1.db");
  WriteVersionOneFile(old_file);

  // Read-only, it is refused until a writer has migrated it.
  StoreOptions read_only;
  read_only.read_only = true;
  const auto early = SessionStore::Open(old_file, read_only);
  ASSERT_FALSE(early.has_value());
  EXPECT_THAT(early.error().message, HasSubstr("schema version 1 is older than 3"));

  {
    auto store = SessionStore::Open(old_file);
    ASSERT_TRUE(store.has_value()) << store.error().message;
    EXPECT_EQ(store->SchemaVersion(), 3);

    const auto session = store->GetSession(5);
    ASSERT_TRUE(session.has_value()) << session.error().message;
    EXPECT_EQ(session->name, "old range day");
    EXPECT_EQ(session->state, SessionState::kEnded);
    EXPECT_EQ(session->created_utc, "2026-01-02T03:04:05.678Z");
    EXPECT_EQ(session->origin_longitude_deg, -115.0342);
    EXPECT_EQ(session->last_tick, 90'000u);
    const auto participants = store->Participants(5);
    ASSERT_EQ(participants->size(), 1u);
    EXPECT_EQ((*participants)[0].callsign, "VIPER 1");
    EXPECT_EQ((*participants)[0].joined_tick, 1'000u);
    const auto entities = store->Entities(5);
    ASSERT_EQ(entities->size(), 2u);
    EXPECT_EQ((*entities)[0].kind, "aircraft");
    EXPECT_EQ((*entities)[0].created_tick, 1'000u);
    // Version 3 knows how the debrief shows what version 1 recorded.
    EXPECT_EQ((*entities)[0].display_name, "F-16C");
    EXPECT_EQ((*entities)[0].acmi_type, "Air+FixedWing");
    EXPECT_EQ((*entities)[0].effectors, (std::vector<std::string>{"elevator_rad", "aileron_rad", "rudder_rad",
                                                                  "power_percent", "afterburner_ratio"}));
    EXPECT_EQ((*entities)[1].display_name, "Truck");
    EXPECT_EQ((*entities)[1].acmi_type, "Ground+Vehicle");
    EXPECT_TRUE((*entities)[1].effectors.empty());

    // Old events read back with none of the new fields.
    const auto events = store->Events(5);
    ASSERT_TRUE(events.has_value()) << events.error().message;
    ASSERT_EQ(events->size(), 2u);
    ExpectSameEvent((*events)[0], EventRecord{5, 1000, "joined", 1, "VIPER 1"});
    ExpectSameEvent((*events)[1], EventRecord{5, 80000, "crashed", 1, "at 412 kt"});

    EXPECT_EQ(*store->SampleCount(5), 2);
    std::vector<SampleRecord> samples;
    ASSERT_TRUE(store
                    ->ForEachSample(5,
                                    [&](const SampleRecord& s) {
                                      samples.push_back(s);
                                      return true;
                                    })
                    .has_value());
    ASSERT_EQ(samples.size(), 2u);
    EXPECT_EQ(samples[0].north_m, 10.5);
    EXPECT_EQ(samples[0].east_m, -20.25);
    EXPECT_EQ(samples[1].down_m, -3047.5);
    EXPECT_EQ(samples[1].health, 99u);
    EXPECT_TRUE(std::isnan(samples[1].mach));  // never written in v1 either
    // The F-16's surfaces and power became its first effectors; its afterburner ratio
    // is the power's share above military (50 %), as the debrief computed it before.
    EXPECT_EQ(samples[0].effectors[0], -0.05);
    EXPECT_EQ(samples[0].effectors[1], 0.01);
    EXPECT_EQ(samples[0].effectors[2], 0.002);
    EXPECT_EQ(samples[0].effectors[3], 75.0);
    EXPECT_EQ(samples[0].effectors[4], 0.5);
    EXPECT_EQ(samples[1].effectors[4], 0.0);
    EXPECT_TRUE(std::isnan(samples[0].effectors[5]));
    EXPECT_EQ(samples[0].throttle, 0.8);

    // The old session takes gunnery now.
    EXPECT_TRUE(store->Scores(5)->empty());
    const ScoreRecord score = MakeScore(5, 1, "VIPER 1", 300, 30, 2'000, {{9, 70'000}});
    ASSERT_TRUE(store->SaveScores(5, std::vector{score}).has_value());
    ASSERT_TRUE(store->AppendEvents(std::vector{RoundFired(5, 85'000, 1, 1)}).has_value());
  }

  // Reopened: migrated once, still all there.
  auto store = SessionStore::Open(old_file);
  ASSERT_TRUE(store.has_value()) << store.error().message;
  EXPECT_EQ(store->SchemaVersion(), 3);
  EXPECT_EQ(store->Events(5)->size(), 3u);
  EXPECT_EQ(store->Events(5)->back().round_id, 1u);
  ASSERT_EQ(store->Scores(5)->size(), 1u);
  EXPECT_EQ(store->Scores(5)->front().kills.size(), 1u);

  SQLite::Database raw(old_file.string(), SQLite::OPEN_READONLY);
  EXPECT_EQ(raw.execAndGet("PRAGMA user_version").getInt(), 3);
  std::set<std::string> event_columns;
  SQLite::Statement columns(raw, "SELECT name FROM pragma_table_info('events')");
  while (columns.executeStep()) event_columns.insert(columns.getColumn(0).getString());
  for (const char* column :
       {"other_entity_id", "round_id", "position_north_m", "position_east_m", "position_down_m",
        "velocity_north_mps", "velocity_east_mps", "velocity_down_mps", "local_x_m", "local_y_m",
        "local_z_m"})
    EXPECT_TRUE(event_columns.count(column)) << column;
  EXPECT_TRUE(raw.tableExists("scores"));
  EXPECT_TRUE(raw.tableExists("kills"));
  EXPECT_EQ(raw.execAndGet("SELECT count(*) FROM sqlite_master WHERE type = 'view' AND "
                           "name = 'score_summary'")
                .getInt(),
            1);
  EXPECT_EQ(raw.execAndGet("SELECT count(*) FROM sqlite_master WHERE type = 'index' AND "
                           "name = 'kills_by_session'")
                .getInt(),
            1);
  SQLite::Statement foreign_keys(raw, "PRAGMA foreign_key_check");
  EXPECT_FALSE(foreign_keys.executeStep()) << "a row breaks a foreign key";
}

}  // namespace
}  // namespace sortie::db
