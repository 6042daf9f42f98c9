// Speed and memory of the debrief exports on a long session (the case: one hour
// of 20 aircraft sampled at 50 Hz, 3.6 million samples, with hits and kills). Makes the
// database once (a real SQLite file, filled through the store as the recorder fills
// it), then runs each export in a child process and prints its wall time, its peak
// resident memory (the child's own, from wait4) and the file sizes. Run on demand:
//   build/release/bin/sortie_export_bench [--aircraft 20] [--minutes 60] [--dir DIR]
// Figures go to docs/PERFORMANCE.md.
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include "db/export/session_export.h"
#include "db/store.h"

namespace {

namespace fs = std::filesystem;
using namespace sortie;

double Seconds(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
}

// A session of `aircraft` F-16s flying circles for `minutes` at 50 Hz, 10 targets, a hit
// every second and a kill every 30 hits, written in one-second batches.
db::SessionId MakeSession(db::SessionStore& store, int aircraft, int minutes) {
  db::SessionRecord s;
  s.name = "export benchmark";
  s.state = db::SessionState::kEnded;
  s.created_utc = s.started_utc = "2026-12-16T09:00:00.000Z";
  s.origin_latitude_deg = 22.99;
  s.origin_longitude_deg = 120.21;
  s.crash_policy = "respawn";
  const db::SessionId id = *store.CreateSession(s);
  for (int a = 1; a <= aircraft; ++a) {
    db::EntityRecord e{id, static_cast<db::EntityId>(a), "aircraft", "f16", "VIPER" + std::to_string(a), 0, 0};
    e.display_name = "F-16C";
    e.acmi_type = "Air+FixedWing";
    e.effectors = {"elevator_rad", "aileron_rad", "rudder_rad", "power_percent", "afterburner_ratio"};
    (void)store.AddEntity(e);
  }
  for (int t = 0; t < 10; ++t)
    (void)store.AddEntity({id, static_cast<db::EntityId>(100 + t), "target", "truck", "truck-" + std::to_string(t), 0, 0});
  std::vector<db::SampleRecord> batch;
  std::vector<db::EventRecord> events;
  int hits = 0;
  const db::Tick end = static_cast<db::Tick>(minutes) * 60'000;
  for (db::Tick tick = 20; tick <= end; tick += 20) {
    const double t = static_cast<double>(tick) / 1000.0;
    for (int a = 1; a <= aircraft; ++a) {
      db::SampleRecord r;
      r.session_id = id;
      r.entity_id = static_cast<db::EntityId>(a);
      r.tick = tick;
      const double phase = t / 60.0 + a;  // a one-minute circle of 1.5 km
      r.north_m = 1500.0 * std::cos(phase) + 200.0 * a;
      r.east_m = 1500.0 * std::sin(phase);
      r.down_m = -1000.0 - 20.0 * a;
      r.latitude_deg = 22.99 + r.north_m / 111'000.0;
      r.longitude_deg = 120.21 + r.east_m / 102'000.0;
      r.altitude_m = -r.down_m;
      r.roll_rad = 0.6;
      r.pitch_rad = 0.05 * std::sin(t);
      r.yaw_rad = std::remainder(phase + M_PI / 2, 2 * M_PI);
      r.airspeed_mps = 160.0 + 5.0 * std::sin(t / 7.0);
      r.alpha_rad = 0.06;
      r.mach = r.airspeed_mps / 336.0;
      r.throttle = 0.6;
      r.effectors = {-0.02, 0.01, 0.0, 40.0, 0.0};
      r.nz_g = 1.25;
      r.health = 30;
      batch.push_back(r);
    }
    if (tick % 1000 == 0) {
      for (int t = 0; t < 10; ++t) {  // the targets stand still
        db::SampleRecord r;
        r.session_id = id;
        r.entity_id = static_cast<db::EntityId>(100 + t);
        r.tick = tick;
        r.latitude_deg = 23.0 + 0.001 * t;
        r.longitude_deg = 120.3;
        r.altitude_m = 10.0;
        r.health = 30;
        batch.push_back(r);
      }
      const auto shooter = static_cast<db::EntityId>(1 + hits % aircraft);
      events.push_back({id, tick, "hit", static_cast<db::EntityId>(100 + (hits / 30) % 10), "VIPER hit a truck",
                        shooter, static_cast<std::uint32_t>(hits + 1)});
      ++hits;
      (void)store.AppendSamples(batch);
      (void)store.AppendEvents(events);
      batch.clear();
      events.clear();
    }
  }
  return id;
}

struct ChildRun {
  double seconds = 0.0;
  long peak_kib = 0;
  int status = -1;
};

// Runs `body` in a child process: its wall time and its own peak resident set.
template <typename Body>
ChildRun InChild(Body body) {
  const auto start = std::chrono::steady_clock::now();
  const pid_t pid = ::fork();
  if (pid == 0) std::_Exit(body() ? 0 : 1);
  ChildRun run;
  struct rusage usage {};
  ::wait4(pid, &run.status, 0, &usage);
  run.seconds = Seconds(start);
  run.peak_kib = usage.ru_maxrss;
  return run;
}

}  // namespace

int main(int argc, char** argv) {
  int aircraft = 20, minutes = 60;
  fs::path dir = fs::temp_directory_path() / "sortie-export-bench";
  for (int i = 1; i + 1 < argc; i += 2) {
    if (std::strcmp(argv[i], "--aircraft") == 0) aircraft = std::atoi(argv[i + 1]);
    if (std::strcmp(argv[i], "--minutes") == 0) minutes = std::atoi(argv[i + 1]);
    if (std::strcmp(argv[i], "--dir") == 0) dir = argv[i + 1];
  }
  fs::create_directories(dir);
  const fs::path database = dir / ("session-" + std::to_string(aircraft) + "x" + std::to_string(minutes) + "min.db");
  db::SessionId session = 1;
  if (!fs::exists(database)) {
    const auto start = std::chrono::steady_clock::now();
    auto store = db::SessionStore::Open(database);
    if (!store) {
      std::fprintf(stderr, "%s\n", store.error().message.c_str());
      return 1;
    }
    session = MakeSession(*store, aircraft, minutes);
    std::printf("made %s in %.1f s\n", database.c_str(), Seconds(start));
  }
  std::printf("database: %d aircraft, %d min at 50 Hz, %.1f MB\n", aircraft, minutes,
              static_cast<double>(fs::file_size(database)) / 1e6);

  const auto report = [&](const char* what, const fs::path& out, const ChildRun& run) {
    std::uintmax_t bytes = 0;
    if (fs::is_directory(out)) {
      for (const auto& f : fs::directory_iterator(out)) bytes += f.file_size();
    } else if (fs::exists(out)) {
      bytes = fs::file_size(out);
    }
    std::printf("%-10s %6.2f s  peak %6.1f MB  output %7.1f MB  %s\n", what, run.seconds,
                static_cast<double>(run.peak_kib) / 1024.0, static_cast<double>(bytes) / 1e6,
                run.status == 0 ? "ok" : "FAILED");
  };
  for (const bool zip : {false, true}) {
    const fs::path out = dir / (zip ? "session.zip.acmi" : "session.txt.acmi");
    const ChildRun run = InChild([&] {
      auto store = db::SessionStore::Open(database, {.read_only = true});
      return store && debrief::ExportAcmi(*store, session, out, zip).has_value();
    });
    report(zip ? "acmi zip" : "acmi text", out, run);
  }
  const fs::path csv = dir / "csv";
  const ChildRun run = InChild([&] {
    auto store = db::SessionStore::Open(database, {.read_only = true});
    return store && debrief::ExportCsv(*store, session, csv).has_value();
  });
  report("csv", csv, run);
  // The baseline a process of this size needs: opening the store and nothing else.
  const ChildRun idle = InChild([&] { return db::SessionStore::Open(database, {.read_only = true}).has_value(); });
  report("open only", dir / "none", idle);
  return 0;
}
