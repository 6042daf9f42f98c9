#include "db/store.h"

#include <SQLiteCpp/Database.h>
#include <SQLiteCpp/Exception.h>
#include <SQLiteCpp/Statement.h>
#include <SQLiteCpp/Transaction.h>
#include <sqlite3.h>
#include <unistd.h>

#include <array>
#include <atomic>
#include <cstdio>
#include <exception>
#include <limits>
#include <optional>
#include <system_error>
#include <type_traits>
#include <utility>

namespace sortie::db {
namespace {

// ---------------------------------------------------------------------------------------
// Schema. Each migration is frozen once released: a change to the schema is a new entry
// with the next version, never an edit of an old one, because files written by older
// builds are migrated by replaying the entries they have not seen.

struct Migration {
  int version;
  const char* sql;
};

constexpr Migration kMigrations[] = {
    {1, R"sql(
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
)sql"},
    {2, R"sql(
-- Gunnery. The new event columns are NULL for "none": for every row written by version 1,
-- and for a 0 id or an empty optional in the record. A NaN component is NULL too.
ALTER TABLE events ADD COLUMN other_entity_id    INTEGER;  -- hit, destroyed: the shooter
ALTER TABLE events ADD COLUMN round_id           INTEGER;
ALTER TABLE events ADD COLUMN position_north_m   REAL;     -- range coordinates
ALTER TABLE events ADD COLUMN position_east_m    REAL;
ALTER TABLE events ADD COLUMN position_down_m    REAL;
ALTER TABLE events ADD COLUMN velocity_north_mps REAL;
ALTER TABLE events ADD COLUMN velocity_east_mps  REAL;
ALTER TABLE events ADD COLUMN velocity_down_mps  REAL;
ALTER TABLE events ADD COLUMN local_x_m          REAL;     -- hit: in the target's own frame
ALTER TABLE events ADD COLUMN local_y_m          REAL;
ALTER TABLE events ADD COLUMN local_z_m          REAL;

-- Each shooter's score as it stood when the session ended; SaveScores replaces a
-- session's rows (and its kills) as a whole.
CREATE TABLE scores (
  session_id        INTEGER NOT NULL REFERENCES sessions (id),
  entity_id         INTEGER NOT NULL,
  callsign          TEXT    NOT NULL,
  rounds_fired      INTEGER NOT NULL,
  hits              INTEGER NOT NULL,
  targets_destroyed INTEGER NOT NULL,
  first_round_tick  INTEGER NOT NULL,  -- 0: never fired
  PRIMARY KEY (session_id, entity_id)
) WITHOUT ROWID;

-- The targets each shooter destroyed; id keeps the order among kills of the same tick.
CREATE TABLE kills (
  id         INTEGER PRIMARY KEY,
  session_id INTEGER NOT NULL REFERENCES sessions (id),
  entity_id  INTEGER NOT NULL,  -- the shooter
  target_id  INTEGER NOT NULL,
  tick       INTEGER NOT NULL,
  FOREIGN KEY (session_id, entity_id) REFERENCES scores (session_id, entity_id)
);
-- Scores' read order, and the foreign key's lookup when scores are replaced.
CREATE INDEX kills_by_session ON kills (session_id, entity_id, tick);

-- For the debrief: accuracy is NULL for a shooter who never fired, seconds_to_first_kill
-- (from the first round to the first kill) for one who destroyed nothing.
CREATE VIEW score_summary AS
SELECT s.session_id, s.entity_id, s.callsign, s.rounds_fired, s.hits, s.targets_destroyed,
       s.first_round_tick,
       CASE WHEN s.rounds_fired > 0 THEN s.hits * 1.0 / s.rounds_fired END AS accuracy,
       CASE WHEN s.rounds_fired > 0 THEN
         (SELECT (min(k.tick) - s.first_round_tick) / 1000.0 FROM kills AS k
          WHERE k.session_id = s.session_id AND k.entity_id = s.entity_id)
       END AS seconds_to_first_kill
FROM scores AS s;
)sql"},
    {3, R"sql(
-- Vehicle types. A sample carries its type's own effectors (effector0..7, named by the
-- entity's row) in place of the F-16's surfaces and engine power, which become the
-- F-16's first four; its fifth, how far into the afterburner it is, is derived from the
-- power as the debrief did before. Entities carry how the debrief shows them.
ALTER TABLE samples RENAME COLUMN elevator_rad TO effector0;
ALTER TABLE samples RENAME COLUMN aileron_rad TO effector1;
ALTER TABLE samples RENAME COLUMN rudder_rad TO effector2;
ALTER TABLE samples RENAME COLUMN power_percent TO effector3;
ALTER TABLE samples ADD COLUMN effector4 REAL;
ALTER TABLE samples ADD COLUMN effector5 REAL;
ALTER TABLE samples ADD COLUMN effector6 REAL;
ALTER TABLE samples ADD COLUMN effector7 REAL;
UPDATE samples SET effector4 = max(0.0, min(1.0, (effector3 - 50.0) / 50.0))
  WHERE effector3 IS NOT NULL AND (session_id, entity_id) IN
        (SELECT session_id, entity_id FROM entities WHERE kind = 'aircraft' AND type = 'f16');

ALTER TABLE entities ADD COLUMN display_name TEXT NOT NULL DEFAULT '';
ALTER TABLE entities ADD COLUMN acmi_type    TEXT NOT NULL DEFAULT '';
ALTER TABLE entities ADD COLUMN effectors    TEXT NOT NULL DEFAULT '';  -- comma-separated names
-- What every row written before version 3 was: F-16s, and the built-in target meshes.
UPDATE entities SET display_name = 'F-16C', acmi_type = 'Air+FixedWing',
       effectors = 'elevator_rad,aileron_rad,rudder_rad,power_percent,afterburner_ratio'
  WHERE kind = 'aircraft' AND type = 'f16';
UPDATE entities SET
  display_name = CASE type WHEN 'truck' THEN 'Truck' WHEN 'tank' THEN 'Tank'
                           WHEN 'container' THEN 'Shipping container' WHEN 'banner' THEN 'Towed banner'
                           WHEN 'drone' THEN 'Target drone' WHEN 'f16' THEN 'F-16C' ELSE 'Target' END,
  acmi_type = CASE type WHEN 'truck' THEN 'Ground+Vehicle' WHEN 'tank' THEN 'Ground+Heavy+Armor+Vehicle+Tank'
                        WHEN 'container' THEN 'Ground+Static+Container' WHEN 'banner' THEN 'Air+Minor+Decoy'
                        WHEN 'drone' THEN 'Air+Light+FixedWing' WHEN 'f16' THEN 'Air+FixedWing'
                        ELSE 'Ground+Static+Building' END
  WHERE kind = 'target';
)sql"},
};

constexpr int kSchemaVersion = kMigrations[std::size(kMigrations) - 1].version;

// The sample's real-valued fields in column order; INSERT and SELECT are built from this
// list, so it must match the samples table above.
struct RealColumn {
  const char* name;
  double SampleRecord::*field;
};

constexpr RealColumn kSampleReals[] = {
    {"north_m", &SampleRecord::north_m},
    {"east_m", &SampleRecord::east_m},
    {"down_m", &SampleRecord::down_m},
    {"latitude_deg", &SampleRecord::latitude_deg},
    {"longitude_deg", &SampleRecord::longitude_deg},
    {"altitude_m", &SampleRecord::altitude_m},
    {"qw", &SampleRecord::qw},
    {"qx", &SampleRecord::qx},
    {"qy", &SampleRecord::qy},
    {"qz", &SampleRecord::qz},
    {"roll_rad", &SampleRecord::roll_rad},
    {"pitch_rad", &SampleRecord::pitch_rad},
    {"yaw_rad", &SampleRecord::yaw_rad},
    {"v_north_mps", &SampleRecord::v_north_mps},
    {"v_east_mps", &SampleRecord::v_east_mps},
    {"v_down_mps", &SampleRecord::v_down_mps},
    {"airspeed_mps", &SampleRecord::airspeed_mps},
    {"alpha_rad", &SampleRecord::alpha_rad},
    {"beta_rad", &SampleRecord::beta_rad},
    {"mach", &SampleRecord::mach},
    {"p_radps", &SampleRecord::p_radps},
    {"q_radps", &SampleRecord::q_radps},
    {"r_radps", &SampleRecord::r_radps},
    {"throttle", &SampleRecord::throttle},
    {"nz_g", &SampleRecord::nz_g},
};

// A field added to SampleRecord needs a column (a new migration) and an entry above.
static_assert(sizeof(SampleRecord) == 2 * sizeof(std::uint32_t) + sizeof(Tick) +
                                          (std::size(kSampleReals) + kMaxEffectors) * sizeof(double) +
                                          2 * sizeof(std::uint32_t),
              "SampleRecord changed: update kSampleReals and add a migration");

std::string SampleColumnList() {
  std::string columns = "session_id, entity_id, tick";
  for (const RealColumn& column : kSampleReals) columns += std::string(", ") + column.name;
  for (std::size_t i = 0; i < kMaxEffectors; ++i) columns += ", effector" + std::to_string(i);
  return columns + ", health, flags";
}

constexpr int kSampleColumnCount = 3 + static_cast<int>(std::size(kSampleReals) + kMaxEffectors) + 2;

// An entity's effector names as stored: comma-separated (names never hold commas).
std::string JoinNames(const std::vector<std::string>& names) {
  std::string out;
  for (const std::string& n : names) out += (out.empty() ? "" : ",") + n;
  return out;
}
std::vector<std::string> SplitNames(const std::string& text) {
  std::vector<std::string> names;
  std::size_t start = 0;
  while (start < text.size()) {
    const std::size_t comma = text.find(',', start);
    const std::size_t end = comma == std::string::npos ? text.size() : comma;
    names.push_back(text.substr(start, end - start));
    start = end + 1;
  }
  return names;
}

std::string InsertSampleSql() {
  std::string sql = "INSERT INTO samples (" + SampleColumnList() + ") VALUES (?";
  for (int i = 1; i < kSampleColumnCount; ++i) sql += ", ?";
  return sql + ")";
}

std::string ForEachSampleSql() {
  return "SELECT " + SampleColumnList() +
         " FROM samples WHERE session_id = ?1 ORDER BY tick, entity_id";
}

constexpr const char* kSessionColumns =
    "id, name, state, created_utc, started_utc, ended_utc, origin_latitude_deg, "
    "origin_longitude_deg, origin_altitude_m, snapshot_rate_hz, sample_rate_hz, crash_policy, "
    "last_tick";

// ---------------------------------------------------------------------------------------
// Small helpers.

// SQLite stores integers as signed 64-bit; ticks never come near 2^63, and the cast back
// restores the same bits either way.
std::int64_t ToSql(Tick tick) { return static_cast<std::int64_t>(tick); }
Tick TickFrom(const SQLite::Column& column) { return static_cast<Tick>(column.getInt64()); }
std::uint32_t U32From(const SQLite::Column& column) {
  return static_cast<std::uint32_t>(column.getInt64());
}

// The events' optional columns: NULL for an id of 0 or an empty optional (and for every
// row written before migration 2).
void BindIdOrNull(SQLite::Statement& statement, int index, std::uint32_t id) {
  if (id == 0)
    statement.bind(index);
  else
    statement.bind(index, id);
}
std::uint32_t IdOrZeroFrom(const SQLite::Column& column) {
  return column.isNull() ? 0 : U32From(column);
}
// Binds three parameters from `index` on. SQLite stores a NaN component as NULL.
void BindXyzOrNull(SQLite::Statement& statement, int index, const std::optional<Xyz>& value) {
  if (value) {
    statement.bind(index, value->x);
    statement.bind(index + 1, value->y);
    statement.bind(index + 2, value->z);
  } else {
    statement.bind(index);
    statement.bind(index + 1);
    statement.bind(index + 2);
  }
}
double RealOrNanFrom(const SQLite::Column& column) {
  return column.isNull() ? std::numeric_limits<double>::quiet_NaN() : column.getDouble();
}
// Reads three columns from `index` on: empty when all three are NULL, so a value with
// three NaN components comes back empty (SQLite cannot tell the two apart).
std::optional<Xyz> XyzFrom(SQLite::Statement& row, int index) {
  const SQLite::Column x = row.getColumn(index);
  const SQLite::Column y = row.getColumn(index + 1);
  const SQLite::Column z = row.getColumn(index + 2);
  if (x.isNull() && y.isNull() && z.isNull()) return std::nullopt;
  return Xyz{RealOrNanFrom(x), RealOrNanFrom(y), RealOrNanFrom(z)};
}

// A session's events in the order they happened (ReadEvent reads a row).
constexpr const char* kEventsInOrderSql = R"sql(
  SELECT session_id, tick, type, entity_id, text, other_entity_id, round_id,
         position_north_m, position_east_m, position_down_m,
         velocity_north_mps, velocity_east_mps, velocity_down_mps,
         local_x_m, local_y_m, local_z_m
  FROM events WHERE session_id = ? ORDER BY tick, id)sql";

// A cached statement in use: resets it on scope exit, so it never keeps a read snapshot
// open between calls (which would stop WAL checkpoints and hide other connections'
// commits) and is ready for new bindings. Every parameter is re-bound on each use.
class StatementUse {
 public:
  explicit StatementUse(SQLite::Statement& statement) : statement_(statement) {}
  ~StatementUse() { statement_.tryReset(); }
  StatementUse(const StatementUse&) = delete;
  StatementUse& operator=(const StatementUse&) = delete;
  SQLite::Statement* operator->() { return &statement_; }
  SQLite::Statement& operator*() { return statement_; }

 private:
  SQLite::Statement& statement_;
};

// Why an open for writing could not write, when SQLite only says "unable to open" or
// "readonly": the file's or the directory's permissions.
std::string DiagnoseUnwritable(const std::filesystem::path& path) {
  std::error_code ec;
  if (std::filesystem::exists(path, ec) && ::access(path.c_str(), W_OK) != 0)
    return "; the file is read-only";
  std::filesystem::path directory = path.parent_path();
  if (directory.empty()) directory = ".";
  if (::access(directory.c_str(), W_OK) != 0)
    return "; directory " + directory.string() +
           " is not writable (SQLite creates the -wal and -shm files next to the database)";
  return "";
}

}  // namespace

// ---------------------------------------------------------------------------------------

struct SessionStore::Impl {
  Impl(std::filesystem::path file_path, const StoreOptions& store_options,
       SQLite::Database database)
      : path(std::move(file_path)),
        name(path.string()),
        options(store_options),
        db(std::move(database)),
        insert_sample_sql(InsertSampleSql()),
        for_each_sample_sql(ForEachSampleSql()),
        list_sessions_sql(std::string("SELECT ") + kSessionColumns + " FROM sessions ORDER BY id"),
        get_session_sql(std::string("SELECT ") + kSessionColumns + " FROM sessions WHERE id = ?") {}

  Error Fail(const std::string& what) const { return Error{name + ": " + what}; }

  // "<path>: <what SQLite said> (<doing>)", plus a hint where SQLite's words alone
  // would leave the reader guessing.
  Error Describe(const SQLite::Exception& e, const std::string& doing) const {
    std::string message = name + ": " + e.what();
    switch (e.getErrorCode() & 0xff) {
      case SQLITE_BUSY:
      case SQLITE_LOCKED:
        message += "; another connection held its lock past the " +
                   std::to_string(options.busy_timeout_ms) + " ms busy timeout";
        break;
      case SQLITE_CORRUPT:
        message += "; the file is corrupt";
        break;
      case SQLITE_CANTOPEN:
      case SQLITE_READONLY:
      case SQLITE_PERM:
        if (!options.read_only) message += DiagnoseUnwritable(path);
        break;
      default:
        break;
    }
    return Error{message + " (" + doing + ")"};
  }

  SQLite::Statement& Cached(std::unique_ptr<SQLite::Statement>& slot, const char* sql) {
    if (!slot) slot = std::make_unique<SQLite::Statement>(db, sql);
    return *slot;
  }

  // Consumes one permit of FailWritesAfterForTest; false once they are used up.
  bool TakeWritePermit() {
    std::int64_t left = writes_before_failure.load();
    while (left > 0 && !writes_before_failure.compare_exchange_weak(left, left - 1)) {
    }
    return left != 0;  // negative: no failure armed
  }

  // Runs `body` (returning std::expected<T, Error>) in one write transaction: commits if
  // it succeeds, rolls back otherwise. IMMEDIATE takes the write lock up front, so a
  // busy database waits in the busy handler here instead of failing with SQLITE_BUSY
  // when a read transaction would upgrade halfway.
  template <typename Body>
  std::invoke_result_t<Body&> Write(const std::string& doing, Body&& body) {
    using Result = std::invoke_result_t<Body&>;
    try {
      db.exec("BEGIN IMMEDIATE");
      try {
        Result result = body();
        if (result && !TakeWritePermit())
          result = std::unexpected(
              Fail("injected write failure (FailWritesAfterForTest) (" + doing + ")"));
        if (result)
          db.exec("COMMIT");
        else
          db.tryExec("ROLLBACK");
        return result;
      } catch (...) {
        // Some errors (full, I/O) already rolled back; then this one fails harmlessly.
        db.tryExec("ROLLBACK");
        throw;
      }
    } catch (const SQLite::Exception& e) {
      return std::unexpected(Describe(e, doing));
    } catch (const std::exception& e) {
      return std::unexpected(Fail(std::string(e.what()) + " (" + doing + ")"));
    }
  }

  // Runs a read, turning SQLite's exceptions into errors.
  template <typename Body>
  std::invoke_result_t<Body&> Read(const std::string& doing, Body&& body) {
    try {
      return body();
    } catch (const SQLite::Exception& e) {
      return std::unexpected(Describe(e, doing));
    } catch (const std::exception& e) {
      return std::unexpected(Fail(std::string(e.what()) + " (" + doing + ")"));
    }
  }

  std::expected<SessionRecord, Error> SessionFrom(SQLite::Statement& row) const {
    SessionRecord record;
    record.id = U32From(row.getColumn(0));
    record.name = row.getColumn(1).getString();
    const std::string state = row.getColumn(2).getString();
    if (!SessionStateFromString(state, record.state))
      return std::unexpected(
          Fail("session " + std::to_string(record.id) + " has unknown state '" + state + "'"));
    record.created_utc = row.getColumn(3).getString();
    record.started_utc = row.getColumn(4).getString();
    record.ended_utc = row.getColumn(5).getString();
    record.origin_latitude_deg = row.getColumn(6).getDouble();
    record.origin_longitude_deg = row.getColumn(7).getDouble();
    record.origin_altitude_m = row.getColumn(8).getDouble();
    record.snapshot_rate_hz = U32From(row.getColumn(9));
    record.sample_rate_hz = U32From(row.getColumn(10));
    record.crash_policy = row.getColumn(11).getString();
    record.last_tick = TickFrom(row.getColumn(12));
    return record;
  }

  static void ReadSample(SQLite::Statement& row, SampleRecord& sample) {
    sample.session_id = U32From(row.getColumn(0));
    sample.entity_id = U32From(row.getColumn(1));
    sample.tick = TickFrom(row.getColumn(2));
    int index = 3;
    for (const RealColumn& column : kSampleReals) {
      const SQLite::Column value = row.getColumn(index++);
      sample.*column.field =
          value.isNull() ? std::numeric_limits<double>::quiet_NaN() : value.getDouble();
    }
    for (double& effector : sample.effectors) effector = RealOrNanFrom(row.getColumn(index++));
    sample.health = U32From(row.getColumn(index++));
    sample.flags = U32From(row.getColumn(index));
  }

  // A row of kEventsInOrderSql.
  static void ReadEvent(SQLite::Statement& row, EventRecord& e) {
    e.session_id = U32From(row.getColumn(0));
    e.tick = TickFrom(row.getColumn(1));
    e.type = row.getColumn(2).getString();
    e.entity_id = U32From(row.getColumn(3));
    e.text = row.getColumn(4).getString();
    e.other_entity_id = IdOrZeroFrom(row.getColumn(5));
    e.round_id = IdOrZeroFrom(row.getColumn(6));
    e.position_ned_m = XyzFrom(row, 7);
    e.velocity_ned_mps = XyzFrom(row, 10);
    e.point_local_m = XyzFrom(row, 13);
  }

  std::filesystem::path path;
  std::string name;  // path as text: the prefix of every message
  StoreOptions options;
  SQLite::Database db;
  int schema_version = 0;
  // FailWritesAfterForTest's budget: write calls left before failing, or -1 for never.
  std::atomic<std::int64_t> writes_before_failure{-1};

  const std::string insert_sample_sql;
  const std::string for_each_sample_sql;
  const std::string list_sessions_sql;
  const std::string get_session_sql;

  // Prepared on first use and reused for every later call. Declared after db, so they
  // are finalized before the connection closes.
  std::unique_ptr<SQLite::Statement> insert_sample;
  std::unique_ptr<SQLite::Statement> insert_event;
  std::unique_ptr<SQLite::Statement> insert_session;
  std::unique_ptr<SQLite::Statement> update_session_state;
  std::unique_ptr<SQLite::Statement> mark_unfinished_aborted;
  std::unique_ptr<SQLite::Statement> insert_participant;
  std::unique_ptr<SQLite::Statement> insert_entity;
  std::unique_ptr<SQLite::Statement> mark_entity_removed;
  std::unique_ptr<SQLite::Statement> list_sessions;
  std::unique_ptr<SQLite::Statement> get_session;
  std::unique_ptr<SQLite::Statement> participants;
  std::unique_ptr<SQLite::Statement> entities;
  std::unique_ptr<SQLite::Statement> events;
  std::unique_ptr<SQLite::Statement> sample_count;
  std::unique_ptr<SQLite::Statement> last_sample_tick;
  std::unique_ptr<SQLite::Statement> session_exists;
  std::unique_ptr<SQLite::Statement> delete_kills;
  std::unique_ptr<SQLite::Statement> delete_scores;
  std::unique_ptr<SQLite::Statement> insert_score;
  std::unique_ptr<SQLite::Statement> insert_kill;
  std::unique_ptr<SQLite::Statement> scores;
};

// ---------------------------------------------------------------------------------------
// Open: check the path, the file, the lock and the schema in that order, so each failure
// gets its own message, then migrate.

std::expected<SessionStore, Error> SessionStore::Open(const std::filesystem::path& path,
                                                      const StoreOptions& options) {
  const std::string name = path.string();
  const auto fail = [&name](const std::string& what) {
    return std::unexpected(Error{name + ": " + what});
  };

  std::error_code ec;
  const std::filesystem::file_status status = std::filesystem::status(path, ec);
  if (std::filesystem::is_directory(status)) return fail("is a directory, not a database file");
  const bool exists = std::filesystem::exists(status);
  if (options.read_only && !exists) return fail("no such file (opened read-only, so not created)");
  if (!options.read_only && !exists) {
    std::filesystem::path directory = path.parent_path();
    if (directory.empty()) directory = ".";
    if (!std::filesystem::is_directory(directory, ec))
      return fail("directory " + directory.string() + " does not exist (only the file is created)");
  }

  std::unique_ptr<Impl> impl;
  std::string doing = "opening";
  try {
    const int flags =
        options.read_only ? SQLite::OPEN_READONLY : SQLite::OPEN_READWRITE | SQLite::OPEN_CREATE;
    impl = std::make_unique<Impl>(path, options,
                                  SQLite::Database(name, flags, options.busy_timeout_ms));
    SQLite::Database& db = impl->db;

    // SQLite opens a file it may not write read-only without saying so.
    if (!options.read_only && sqlite3_db_readonly(db.getHandle(), "main") == 1)
      return fail("the file is read-only (opened for writing)");

    // The first read parses the header and the schema: it fails for a file that is not
    // a database, and waits out (then fails on) another connection's exclusive lock.
    doing = "reading the schema";
    const int schema_objects = db.execAndGet("SELECT count(*) FROM sqlite_master").getInt();

    // quick_check reads every page (not the index-to-table cross-check of
    // integrity_check), so damage anywhere in the file is found at open rather than
    // halfway through a debrief. It costs one read of the file.
    doing = "checking integrity with PRAGMA quick_check";
    {
      SQLite::Statement check(db, "PRAGMA quick_check(5)");
      std::string problems;
      while (check.executeStep()) {
        const std::string line = check.getColumn(0).getString();
        if (line == "ok") continue;
        problems += (problems.empty() ? "" : "; ") + line;
      }
      if (!problems.empty())
        return fail("database is corrupt: " + problems + " (PRAGMA quick_check)");
    }

    doing = "reading the schema version";
    const int version = db.execAndGet("PRAGMA user_version").getInt();
    if (version > kSchemaVersion)
      return fail("schema version " + std::to_string(version) +
                  " is newer than this build knows (" + std::to_string(kSchemaVersion) +
                  "); use a newer Sortie");
    if (version == 0 && schema_objects > 0)
      return fail("a SQLite database, but not a Sortie session store (user_version 0 with " +
                  std::to_string(schema_objects) + " schema objects)");
    if (options.read_only) {
      if (version < kSchemaVersion)
        return fail(
            version == 0
                ? std::string("an empty database, not a Sortie session store (opened read-only)")
                : "schema version " + std::to_string(version) + " is older than " +
                      std::to_string(kSchemaVersion) + "; open it for writing once to migrate");
      impl->schema_version = version;
      return SessionStore(std::move(impl));
    }

    // Prove now that this connection can write (file and directory permissions, another
    // writer's lock), rather than at the first sample.
    doing = "taking the write lock";
    db.exec("BEGIN IMMEDIATE");
    db.exec("ROLLBACK");

    // WAL: readers (export, debrief) never block the recorder and the recorder never
    // blocks them. synchronous=NORMAL syncs only at checkpoints, not at every commit: a
    // committed transaction survives the process being killed (kill -9 loses at most the
    // recorder's uncommitted 100 ms), but a power cut or OS crash may lose the last
    // commits (never corrupt the file). FULL would fsync each commit (ten per second),
    // which costs the disk more than the guarantee is worth for a training recording.
    doing = "switching to WAL";
    const std::string mode = db.execAndGet("PRAGMA journal_mode = WAL").getString();
    if (mode != "wal")
      return fail("journal_mode is '" + mode + "', not 'wal' (does the file system support WAL?)");
    db.exec("PRAGMA synchronous = NORMAL");
    db.exec("PRAGMA foreign_keys = ON");

    // Each migration in its own transaction; user_version is re-read under the write
    // lock, so two processes opening a fresh file at once migrate it once.
    for (const Migration& migration : kMigrations) {
      if (migration.version <= version) continue;
      doing = "migrating to schema version " + std::to_string(migration.version);
      db.exec("BEGIN IMMEDIATE");
      try {
        if (db.execAndGet("PRAGMA user_version").getInt() < migration.version) {
          db.exec(migration.sql);
          db.exec("PRAGMA user_version = " + std::to_string(migration.version));
        }
        db.exec("COMMIT");
      } catch (...) {
        db.tryExec("ROLLBACK");
        throw;
      }
    }
    impl->schema_version = db.execAndGet("PRAGMA user_version").getInt();
    return SessionStore(std::move(impl));
  } catch (const SQLite::Exception& e) {
    if (impl) return std::unexpected(impl->Describe(e, doing));
    // The connection itself failed to open: no Impl to describe it.
    std::string message = name + ": " + e.what();
    if (!options.read_only) message += DiagnoseUnwritable(path);
    return std::unexpected(Error{message + " (" + doing + ")"});
  } catch (const std::exception& e) {
    return fail(std::string(e.what()) + " (" + doing + ")");
  }
}

SessionStore::SessionStore(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
SessionStore::SessionStore(SessionStore&&) noexcept = default;
SessionStore& SessionStore::operator=(SessionStore&&) noexcept = default;
SessionStore::~SessionStore() = default;

const std::filesystem::path& SessionStore::Path() const { return impl_->path; }
int SessionStore::SchemaVersion() const { return impl_->schema_version; }

// ---------------------------------------------------------------------------------------
// Writes.

std::expected<int, Error> SessionStore::MarkUnfinishedSessionsAborted(const std::string& now_utc) {
  Impl& impl = *impl_;
  return impl.Write("marking unfinished sessions aborted", [&]() -> std::expected<int, Error> {
    // The dead server's last_tick may lag what it recorded; the samples and events tell.
    StatementUse update(impl.Cached(impl.mark_unfinished_aborted, R"sql(
      UPDATE sessions SET
        state = 'aborted',
        ended_utc = ?1,
        last_tick = max(
            last_tick,
            coalesce((SELECT max(tick) FROM samples WHERE session_id = sessions.id), 0),
            coalesce((SELECT max(tick) FROM events WHERE session_id = sessions.id), 0))
      WHERE state IN ('created', 'running', 'paused'))sql"));
    update->bind(1, now_utc);
    return update->exec();
  });
}

std::expected<SessionId, Error> SessionStore::CreateSession(const SessionRecord& record) {
  Impl& impl = *impl_;
  const std::string doing = "creating session '" + record.name + "'";
  return impl.Write(doing, [&]() -> std::expected<SessionId, Error> {
    StatementUse insert(impl.Cached(impl.insert_session, R"sql(
      INSERT INTO sessions (id, name, state, created_utc, started_utc, ended_utc,
                            origin_latitude_deg, origin_longitude_deg, origin_altitude_m,
                            snapshot_rate_hz, sample_rate_hz, crash_policy, last_tick)
      VALUES (NULLIF(?, 0), ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?))sql"));
    insert->bind(1, static_cast<std::int64_t>(record.id));
    insert->bind(2, record.name);
    insert->bind(3, ToString(record.state));
    insert->bind(4, record.created_utc.empty() ? UtcNow() : record.created_utc);
    insert->bind(5, record.started_utc);
    insert->bind(6, record.ended_utc);
    insert->bind(7, record.origin_latitude_deg);
    insert->bind(8, record.origin_longitude_deg);
    insert->bind(9, record.origin_altitude_m);
    insert->bind(10, record.snapshot_rate_hz);
    insert->bind(11, record.sample_rate_hz);
    insert->bind(12, record.crash_policy);
    insert->bind(13, ToSql(record.last_tick));
    insert->exec();
    return static_cast<SessionId>(impl.db.getLastInsertRowid());
  });
}

std::expected<void, Error> SessionStore::UpdateSessionState(SessionId id, SessionState state,
                                                            const std::string& now_utc,
                                                            Tick last_tick) {
  Impl& impl = *impl_;
  const std::string doing = "updating session " + std::to_string(id) + " to " + ToString(state);
  return impl.Write(doing, [&]() -> std::expected<void, Error> {
    StatementUse update(impl.Cached(impl.update_session_state, R"sql(
      UPDATE sessions SET
        state = ?1,
        started_utc = CASE WHEN ?1 = 'running' AND started_utc = ''
                           THEN ?2 ELSE started_utc END,
        ended_utc = CASE WHEN ?1 IN ('ended', 'aborted') AND ended_utc = ''
                         THEN ?2 ELSE ended_utc END,
        last_tick = ?3
      WHERE id = ?4)sql"));
    update->bind(1, ToString(state));
    update->bind(2, now_utc);
    update->bind(3, ToSql(last_tick));
    update->bind(4, id);
    if (update->exec() == 0) return std::unexpected(impl.Fail("no session " + std::to_string(id)));
    return {};
  });
}

std::expected<void, Error> SessionStore::AddParticipant(const ParticipantRecord& record) {
  Impl& impl = *impl_;
  const std::string doing = "adding participant '" + record.client_name + "' to session " +
                            std::to_string(record.session_id);
  return impl.Write(doing, [&]() -> std::expected<void, Error> {
    StatementUse insert(impl.Cached(impl.insert_participant, R"sql(
      INSERT INTO participants (session_id, client_name, role, callsign, entity_id,
                                aircraft_type, joined_utc, joined_tick)
      VALUES (?, ?, ?, ?, ?, ?, ?, ?))sql"));
    insert->bind(1, record.session_id);
    insert->bind(2, record.client_name);
    insert->bind(3, record.role);
    insert->bind(4, record.callsign);
    insert->bind(5, record.entity_id);
    insert->bind(6, record.aircraft_type);
    insert->bind(7, record.joined_utc);
    insert->bind(8, ToSql(record.joined_tick));
    insert->exec();
    return {};
  });
}

std::expected<void, Error> SessionStore::AddEntity(const EntityRecord& record) {
  Impl& impl = *impl_;
  const std::string doing = "adding entity " + std::to_string(record.entity_id) + " to session " +
                            std::to_string(record.session_id);
  return impl.Write(doing, [&]() -> std::expected<void, Error> {
    StatementUse insert(impl.Cached(impl.insert_entity, R"sql(
      INSERT INTO entities (session_id, entity_id, kind, type, callsign, created_tick,
                            removed_tick, display_name, acmi_type, effectors)
      VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?))sql"));
    insert->bind(1, record.session_id);
    insert->bind(2, record.entity_id);
    insert->bind(3, record.kind);
    insert->bind(4, record.type);
    insert->bind(5, record.callsign);
    insert->bind(6, ToSql(record.created_tick));
    insert->bind(7, ToSql(record.removed_tick));
    insert->bind(8, record.display_name);
    insert->bind(9, record.acmi_type);
    insert->bind(10, JoinNames(record.effectors));
    insert->exec();
    return {};
  });
}

std::expected<void, Error> SessionStore::MarkEntityRemoved(SessionId session, EntityId entity,
                                                           Tick tick) {
  Impl& impl = *impl_;
  const std::string which =
      "entity " + std::to_string(entity) + " in session " + std::to_string(session);
  return impl.Write("marking " + which + " removed", [&]() -> std::expected<void, Error> {
    StatementUse update(impl.Cached(impl.mark_entity_removed, R"sql(
      UPDATE entities SET removed_tick = ?3 WHERE session_id = ?1 AND entity_id = ?2)sql"));
    update->bind(1, session);
    update->bind(2, entity);
    update->bind(3, ToSql(tick));
    if (update->exec() == 0) return std::unexpected(impl.Fail("no " + which));
    return {};
  });
}

std::expected<void, Error> SessionStore::AppendEvents(std::span<const EventRecord> events) {
  if (events.empty()) return {};
  Impl& impl = *impl_;
  const std::string doing = "appending " + std::to_string(events.size()) + " events";
  return impl.Write(doing, [&]() -> std::expected<void, Error> {
    StatementUse insert(impl.Cached(impl.insert_event, R"sql(
      INSERT INTO events (session_id, tick, type, entity_id, text, other_entity_id, round_id,
                          position_north_m, position_east_m, position_down_m,
                          velocity_north_mps, velocity_east_mps, velocity_down_mps,
                          local_x_m, local_y_m, local_z_m)
      VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?))sql"));
    for (const EventRecord& event : events) {
      insert->bind(1, event.session_id);
      insert->bind(2, ToSql(event.tick));
      insert->bind(3, event.type);
      insert->bind(4, event.entity_id);
      insert->bind(5, event.text);
      BindIdOrNull(*insert, 6, event.other_entity_id);
      BindIdOrNull(*insert, 7, event.round_id);
      BindXyzOrNull(*insert, 8, event.position_ned_m);
      BindXyzOrNull(*insert, 11, event.velocity_ned_mps);
      BindXyzOrNull(*insert, 14, event.point_local_m);
      insert->exec();
      insert->reset();
    }
    return {};
  });
}

std::expected<void, Error> SessionStore::AppendSamples(std::span<const SampleRecord> samples) {
  if (samples.empty()) return {};
  Impl& impl = *impl_;
  const std::string doing = "appending " + std::to_string(samples.size()) + " samples";
  return impl.Write(doing, [&]() -> std::expected<void, Error> {
    StatementUse insert(impl.Cached(impl.insert_sample, impl.insert_sample_sql.c_str()));
    for (const SampleRecord& sample : samples) {
      insert->bind(1, sample.session_id);
      insert->bind(2, sample.entity_id);
      insert->bind(3, ToSql(sample.tick));
      int index = 4;
      for (const RealColumn& column : kSampleReals) insert->bind(index++, sample.*column.field);
      for (const double effector : sample.effectors) insert->bind(index++, effector);
      insert->bind(index++, sample.health);
      insert->bind(index, sample.flags);
      insert->exec();
      insert->reset();
    }
    return {};
  });
}

std::expected<void, Error> SessionStore::SaveScores(SessionId session,
                                                    std::span<const ScoreRecord> scores) {
  Impl& impl = *impl_;
  const std::string doing =
      "saving " + std::to_string(scores.size()) + " scores of session " + std::to_string(session);
  return impl.Write(doing, [&]() -> std::expected<void, Error> {
    // Checked here, not left to the foreign key, so that an empty list for an unknown
    // session fails too.
    StatementUse exists(impl.Cached(impl.session_exists, R"sql(
      SELECT 1 FROM sessions WHERE id = ?)sql"));
    exists->bind(1, session);
    if (!exists->executeStep())
      return std::unexpected(impl.Fail("no session " + std::to_string(session) + " (" + doing + ")"));
    for (const ScoreRecord& score : scores) {
      if (score.session_id != session)
        return std::unexpected(impl.Fail("the score of entity " + std::to_string(score.entity_id) +
                                         " names session " + std::to_string(score.session_id) + " (" +
                                         doing + ")"));
    }

    // Kills first: they reference the scores they belong to.
    StatementUse delete_kills(impl.Cached(impl.delete_kills, R"sql(
      DELETE FROM kills WHERE session_id = ?)sql"));
    delete_kills->bind(1, session);
    delete_kills->exec();
    StatementUse delete_scores(impl.Cached(impl.delete_scores, R"sql(
      DELETE FROM scores WHERE session_id = ?)sql"));
    delete_scores->bind(1, session);
    delete_scores->exec();

    StatementUse insert_score(impl.Cached(impl.insert_score, R"sql(
      INSERT INTO scores (session_id, entity_id, callsign, rounds_fired, hits,
                          targets_destroyed, first_round_tick)
      VALUES (?, ?, ?, ?, ?, ?, ?))sql"));
    StatementUse insert_kill(impl.Cached(impl.insert_kill, R"sql(
      INSERT INTO kills (session_id, entity_id, target_id, tick) VALUES (?, ?, ?, ?))sql"));
    for (const ScoreRecord& score : scores) {
      insert_score->bind(1, session);
      insert_score->bind(2, score.entity_id);
      insert_score->bind(3, score.callsign);
      insert_score->bind(4, score.rounds_fired);
      insert_score->bind(5, score.hits);
      insert_score->bind(6, score.targets_destroyed);
      insert_score->bind(7, ToSql(score.first_round_tick));
      insert_score->exec();
      insert_score->reset();
      for (const KillRecord& kill : score.kills) {
        insert_kill->bind(1, session);
        insert_kill->bind(2, score.entity_id);
        insert_kill->bind(3, kill.target_id);
        insert_kill->bind(4, ToSql(kill.tick));
        insert_kill->exec();
        insert_kill->reset();
      }
    }
    return {};
  });
}

// ---------------------------------------------------------------------------------------
// Reads.

std::expected<std::vector<SessionRecord>, Error> SessionStore::ListSessions() const {
  Impl& impl = *impl_;
  return impl.Read("listing sessions", [&]() -> std::expected<std::vector<SessionRecord>, Error> {
    StatementUse query(impl.Cached(impl.list_sessions, impl.list_sessions_sql.c_str()));
    std::vector<SessionRecord> sessions;
    while (query->executeStep()) {
      auto session = impl.SessionFrom(*query);
      if (!session) return std::unexpected(session.error());
      sessions.push_back(std::move(*session));
    }
    return sessions;
  });
}

std::expected<SessionRecord, Error> SessionStore::GetSession(SessionId id) const {
  Impl& impl = *impl_;
  const std::string doing = "reading session " + std::to_string(id);
  return impl.Read(doing, [&]() -> std::expected<SessionRecord, Error> {
    StatementUse query(impl.Cached(impl.get_session, impl.get_session_sql.c_str()));
    query->bind(1, id);
    if (!query->executeStep())
      return std::unexpected(impl.Fail("no session " + std::to_string(id)));
    return impl.SessionFrom(*query);
  });
}

std::expected<std::vector<ParticipantRecord>, Error> SessionStore::Participants(
    SessionId id) const {
  Impl& impl = *impl_;
  const std::string doing = "reading participants of session " + std::to_string(id);
  return impl.Read(doing, [&]() -> std::expected<std::vector<ParticipantRecord>, Error> {
    StatementUse query(impl.Cached(impl.participants, R"sql(
      SELECT session_id, client_name, role, callsign, entity_id, aircraft_type, joined_utc,
             joined_tick
      FROM participants WHERE session_id = ? ORDER BY id)sql"));
    query->bind(1, id);
    std::vector<ParticipantRecord> participants;
    while (query->executeStep()) {
      ParticipantRecord& p = participants.emplace_back();
      p.session_id = U32From(query->getColumn(0));
      p.client_name = query->getColumn(1).getString();
      p.role = query->getColumn(2).getString();
      p.callsign = query->getColumn(3).getString();
      p.entity_id = U32From(query->getColumn(4));
      p.aircraft_type = query->getColumn(5).getString();
      p.joined_utc = query->getColumn(6).getString();
      p.joined_tick = TickFrom(query->getColumn(7));
    }
    return participants;
  });
}

std::expected<std::vector<EntityRecord>, Error> SessionStore::Entities(SessionId id) const {
  Impl& impl = *impl_;
  const std::string doing = "reading entities of session " + std::to_string(id);
  return impl.Read(doing, [&]() -> std::expected<std::vector<EntityRecord>, Error> {
    StatementUse query(impl.Cached(impl.entities, R"sql(
      SELECT session_id, entity_id, kind, type, callsign, created_tick, removed_tick,
             display_name, acmi_type, effectors
      FROM entities WHERE session_id = ? ORDER BY entity_id)sql"));
    query->bind(1, id);
    std::vector<EntityRecord> entities;
    while (query->executeStep()) {
      EntityRecord& e = entities.emplace_back();
      e.session_id = U32From(query->getColumn(0));
      e.entity_id = U32From(query->getColumn(1));
      e.kind = query->getColumn(2).getString();
      e.type = query->getColumn(3).getString();
      e.callsign = query->getColumn(4).getString();
      e.created_tick = TickFrom(query->getColumn(5));
      e.removed_tick = TickFrom(query->getColumn(6));
      e.display_name = query->getColumn(7).getString();
      e.acmi_type = query->getColumn(8).getString();
      e.effectors = SplitNames(query->getColumn(9).getString());
    }
    return entities;
  });
}

std::expected<std::vector<EventRecord>, Error> SessionStore::Events(SessionId id) const {
  Impl& impl = *impl_;
  const std::string doing = "reading events of session " + std::to_string(id);
  return impl.Read(doing, [&]() -> std::expected<std::vector<EventRecord>, Error> {
    StatementUse query(impl.Cached(impl.events, kEventsInOrderSql));
    query->bind(1, id);
    std::vector<EventRecord> events;
    while (query->executeStep()) Impl::ReadEvent(*query, events.emplace_back());
    return events;
  });
}

std::expected<std::vector<ScoreRecord>, Error> SessionStore::Scores(SessionId id) const {
  Impl& impl = *impl_;
  const std::string doing = "reading scores of session " + std::to_string(id);
  return impl.Read(doing, [&]() -> std::expected<std::vector<ScoreRecord>, Error> {
    // One statement, so the scores and their kills come from the same snapshot even while
    // another connection replaces them. A score without kills gives one row of NULLs.
    StatementUse query(impl.Cached(impl.scores, R"sql(
      SELECT s.entity_id, s.callsign, s.rounds_fired, s.hits, s.targets_destroyed,
             s.first_round_tick, k.target_id, k.tick
      FROM scores AS s
      LEFT JOIN kills AS k ON k.session_id = s.session_id AND k.entity_id = s.entity_id
      WHERE s.session_id = ?
      ORDER BY s.entity_id, k.tick, k.id)sql"));
    query->bind(1, id);
    std::vector<ScoreRecord> scores;
    while (query->executeStep()) {
      const EntityId entity = U32From(query->getColumn(0));
      if (scores.empty() || scores.back().entity_id != entity) {
        ScoreRecord& score = scores.emplace_back();
        score.session_id = id;
        score.entity_id = entity;
        score.callsign = query->getColumn(1).getString();
        score.rounds_fired = U32From(query->getColumn(2));
        score.hits = U32From(query->getColumn(3));
        score.targets_destroyed = U32From(query->getColumn(4));
        score.first_round_tick = TickFrom(query->getColumn(5));
      }
      if (!query->getColumn(6).isNull())
        scores.back().kills.push_back({U32From(query->getColumn(6)), TickFrom(query->getColumn(7))});
    }
    return scores;
  });
}

std::expected<std::int64_t, Error> SessionStore::SampleCount(SessionId id) const {
  Impl& impl = *impl_;
  const std::string doing = "counting samples of session " + std::to_string(id);
  return impl.Read(doing, [&]() -> std::expected<std::int64_t, Error> {
    StatementUse query(impl.Cached(impl.sample_count, R"sql(
      SELECT count(*) FROM samples WHERE session_id = ?)sql"));
    query->bind(1, id);
    query->executeStep();
    return query->getColumn(0).getInt64();
  });
}

std::expected<Tick, Error> SessionStore::LastSampleTick(SessionId id) const {
  Impl& impl = *impl_;
  const std::string doing = "reading the last sample tick of session " + std::to_string(id);
  return impl.Read(doing, [&]() -> std::expected<Tick, Error> {
    StatementUse query(impl.Cached(impl.last_sample_tick, R"sql(
      SELECT coalesce(max(tick), 0) FROM samples WHERE session_id = ?)sql"));
    query->bind(1, id);
    query->executeStep();
    return TickFrom(query->getColumn(0));
  });
}

std::expected<void, Error> SessionStore::ForEachSample(
    SessionId id, const std::function<bool(const SampleRecord&)>& visit) const {
  Impl& impl = *impl_;
  const std::string doing = "reading samples of session " + std::to_string(id);
  return impl.Read(doing, [&]() -> std::expected<void, Error> {
    // A statement of its own rather than a cached one, so `visit` may use the store.
    // Stepping it holds one row at a time; the index gives the order, so nothing sorts.
    SQLite::Statement query(impl.db, impl.for_each_sample_sql);
    query.bind(1, id);
    SampleRecord sample;
    while (query.executeStep()) {
      Impl::ReadSample(query, sample);
      if (!visit(sample)) break;
    }
    return {};
  });
}

std::expected<void, Error> SessionStore::Replay(SessionId id, const std::function<bool(const EventRecord&)>& on_event,
                                                const std::function<bool(const SampleRecord&)>& on_sample) const {
  Impl& impl = *impl_;
  const std::string doing = "replaying session " + std::to_string(id);
  return impl.Read(doing, [&]() -> std::expected<void, Error> {
    // One read transaction: both statements see the same snapshot while a writer
    // commits. Each is stepped one row ahead of what has been visited.
    SQLite::Transaction snapshot(impl.db);
    SQLite::Statement events(impl.db, kEventsInOrderSql), samples(impl.db, impl.for_each_sample_sql);
    events.bind(1, id);
    samples.bind(1, id);
    EventRecord event;
    SampleRecord sample;
    bool have_event = events.executeStep(), have_sample = samples.executeStep();
    if (have_event) Impl::ReadEvent(events, event);
    if (have_sample) Impl::ReadSample(samples, sample);
    while (have_event || have_sample) {
      if (have_event && (!have_sample || event.tick <= sample.tick)) {
        if (!on_event(event)) return {};
        if ((have_event = events.executeStep())) Impl::ReadEvent(events, event);
      } else {
        if (!on_sample(sample)) return {};
        if ((have_sample = samples.executeStep())) Impl::ReadSample(samples, sample);
      }
    }
    return {};
  });
}

// ---------------------------------------------------------------------------------------
// Test hooks.

void SessionStore::FailWritesAfterForTest(int n) {
  impl_->writes_before_failure.store(n < 0 ? 0 : n);
}

void SessionStore::ClearWriteFailuresForTest() { impl_->writes_before_failure.store(-1); }

std::expected<void, Error> SessionStore::LimitSizeForTest(std::int64_t extra_pages) {
  Impl& impl = *impl_;
  return impl.Read("limiting the file size", [&]() -> std::expected<void, Error> {
    const std::int64_t pages = impl.db.execAndGet("PRAGMA page_count").getInt64();
    impl.db.exec("PRAGMA max_page_count = " + std::to_string(pages + extra_pages));
    return {};
  });
}

std::expected<std::string, Error> SessionStore::ForEachSamplePlanForTest() const {
  Impl& impl = *impl_;
  return impl.Read("explaining ForEachSample", [&]() -> std::expected<std::string, Error> {
    SQLite::Statement explain(impl.db, "EXPLAIN QUERY PLAN " + impl.for_each_sample_sql);
    explain.bind(1, 1);
    std::string plan;
    while (explain.executeStep()) plan += explain.getColumn(3).getString() + "\n";
    return plan;
  });
}

// ---------------------------------------------------------------------------------------

std::string FormatUtc(std::chrono::system_clock::time_point time) {
  using namespace std::chrono;
  const auto ms = floor<milliseconds>(time);
  const auto day = floor<days>(ms);
  const year_month_day date{day};
  const hh_mm_ss clock{ms - day};
  char text[32];
  std::snprintf(
      text, sizeof text, "%04d-%02u-%02uT%02d:%02d:%02d.%03dZ", static_cast<int>(date.year()),
      static_cast<unsigned>(date.month()), static_cast<unsigned>(date.day()),
      static_cast<int>(clock.hours().count()), static_cast<int>(clock.minutes().count()),
      static_cast<int>(clock.seconds().count()), static_cast<int>(clock.subseconds().count()));
  return text;
}

std::string UtcNow() { return FormatUtc(std::chrono::system_clock::now()); }

}  // namespace sortie::db
