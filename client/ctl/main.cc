// sortie-ctl: the instructor's command line. Creates, lists, starts, pauses, resumes and
// ends sessions, shows a session's aircraft, freezes, repositions or removes them, places and
// removes gunnery targets and shows the scores; exports and debriefs recorded sessions
// (from the database file, no server needed).
// Exit codes: 0 done, 1 the server refused (the error code and message are printed) or
// could not be reached, or the instructor token could not be read, or an export or debrief
// failed,
// 2 bad usage.
#include <CLI/CLI.hpp>

#include "shared/common/command_line.h"
#include <charconv>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include "client/ctl/commands.h"
#include "client/ctl/export_command.h"
#include "shared/common/instructor_token.h"

namespace {

using namespace sortie;

// Splits "a;b;c" at `separator`.
std::vector<std::string> Split(const std::string& text, char separator) {
  std::vector<std::string> parts;
  std::size_t start = 0;
  while (start <= text.size()) {
    const std::size_t end = std::min(text.find(separator, start), text.size());
    parts.push_back(text.substr(start, end - start));
    start = end + 1;
  }
  return parts;
}

std::expected<std::vector<double>, Error> ParseNumbers(const std::string& text, std::size_t count,
                                                       const std::string& what) {
  std::vector<double> values;
  for (const std::string& part : Split(text, ',')) {
    double value = 0.0;
    const auto [end, ec] = std::from_chars(part.data(), part.data() + part.size(), value);
    if (ec != std::errc() || end != part.data() + part.size() || part.empty())
      return std::unexpected(Error{what + ": '" + text + "' is not " + std::to_string(count) + " numbers"});
    values.push_back(value);
  }
  if (values.size() != count)
    return std::unexpected(Error{what + ": '" + text + "' is not " + std::to_string(count) + " numbers"});
  return values;
}

// "LAT,LON,ALT" in degrees and metres.
std::expected<v1::Geodetic, Error> ParseOrigin(const std::string& text) {
  auto values = ParseNumbers(text, 3, "--origin");
  if (!values) return std::unexpected(Error{"--origin: '" + text + "' is not LAT,LON,ALT (three numbers)"});
  v1::Geodetic g;
  g.set_latitude_deg((*values)[0]);
  g.set_longitude_deg((*values)[1]);
  g.set_altitude_m((*values)[2]);
  return g;
}

// `sortie-ctl target place` as given on the command line.
struct TargetOptions {
  std::string mesh;
  std::optional<double> north, east, lat, lon;
  double altitude = 0.0;
  std::uint32_t count = 1;
  double radius = 0.0;
  std::uint64_t seed = 0;
  double heading = 0.0;
  std::uint32_t health = 0;
  std::string path;
  double speed = 0.0;
  bool loop = false;
  std::string label;
};

// The request; the server checks the values (range, limits) and names what is wrong.
std::expected<v1::InstructorCommand::PlaceTargets, Error> MakePlacement(const TargetOptions& o) {
  v1::InstructorCommand::PlaceTargets p;
  p.set_mesh(o.mesh);
  if (o.lat && o.lon) {
    p.mutable_at_geodetic()->set_latitude_deg(*o.lat);
    p.mutable_at_geodetic()->set_longitude_deg(*o.lon);
    p.mutable_at_geodetic()->set_altitude_m(o.altitude);
  } else if (o.north && o.east) {
    p.mutable_at()->set_north_m(*o.north);
    p.mutable_at()->set_east_m(*o.east);
    p.mutable_at()->set_altitude_m(o.altitude);
  } else {
    return std::unexpected(Error{"target place: give --north and --east, or --lat and --lon"});
  }
  p.set_count(o.count);
  p.set_radius_m(o.radius);
  p.set_seed(o.seed);
  p.set_heading_deg(o.heading);
  p.set_health(o.health);
  if (!o.path.empty()) {
    for (const std::string& waypoint : Split(o.path, ';')) {
      auto values = ParseNumbers(waypoint, 3, "--path");
      if (!values) return std::unexpected(values.error());
      v1::RangePoint* point = p.add_path();
      point->set_north_m((*values)[0]);
      point->set_east_m((*values)[1]);
      point->set_altitude_m((*values)[2]);
    }
  }
  p.set_speed_mps(o.speed);
  p.set_loop(o.loop);
  p.set_label(o.label);
  return p;
}

int Run(int argc, char** argv) {
  CLI::App app{"sortie-ctl: the instructor's command line for a Sortie range server"};
  app.fallthrough();  // --server, --token and --db may follow the command too
  app.require_subcommand(1);
  std::string server = "127.0.0.1:" + std::to_string(link::kDefaultPort), token,
              database = "./sortie.db";
  app.add_option("--server", server, "range server host:port (default 127.0.0.1:47800)");
  auto* token_opt =
      app.add_option("--token", token, "instructor token (default: read from <db>.token)");
  app.add_option("--db", database,
                 "the server's database; the token is read from <db>.token (default ./sortie.db)");

  std::uint32_t session_id = 0, entity_id = 0, hz = 0;

  CLI::App* session = app.add_subcommand("session", "create, list, run and inspect sessions");
  session->require_subcommand(1);
  CLI::App* create =
      session->add_subcommand("create", "create a session (prints its id and join code)");
  std::string name, join_code, crash_policy, origin;
  std::uint32_t snapshot_rate = 0, sample_rate = 0;
  create->add_option("--name", name, "session name");
  create->add_option("--join-code", join_code,
                     "the code trainees join with (default: generated, 6 digits)");
  create->add_option("--snapshot-rate", snapshot_rate,
                     "snapshots per second, 10..250 (default 60)");
  create->add_option("--sample-rate", sample_rate,
                     "recorded samples per second per aircraft, 1..250 (default 50)");
  create->add_option("--crash-policy", crash_policy, "respawn or remove (default respawn)")
      ->check(CLI::IsMember({"respawn", "remove"}));
  create->add_option("--origin", origin, "range origin LAT,LON,ALT (degrees, degrees, metres)");
  double spawn_altitude = 0.0, spawn_airspeed = 0.0;
  create->add_option("--spawn-altitude", spawn_altitude,
                     "metres above mean sea level aircraft appear at (default 3000; low for strafing)");
  create->add_option("--spawn-airspeed", spawn_airspeed, "metres per second aircraft appear at (default 160)");
  std::string control_mode;
  create->add_option("--control-mode", control_mode,
                     "normal (each type's own) or assisted (a trainer's rate command) (default normal)")
      ->check(CLI::IsMember({"normal", "assisted"}));
  bool spawn_in_air = false;
  create->add_flag("--spawn-in-air", spawn_in_air, "types with landing gear start in the air too (not on the runway)");
  // The weather, for `session create` and `weather`.
  double wind_kt = 0.0, wind_from = 0.0;
  std::string turbulence = "none";
  std::uint64_t weather_seed = 0;
  std::uint32_t cloud_oktas = 0;
  double cloud_base_m = 1500.0;
  std::optional<double> cloud_tops_m;
  const auto add_weather = [&](CLI::App* c) {
    c->add_option("--wind-kt", wind_kt, "steady wind at 10 m above the ground, knots (0..100)");
    c->add_option("--wind-from", wind_from, "direction the wind blows from, degrees true (0..360)");
    c->add_option("--turbulence", turbulence, "none, light, moderate or severe (Dryden, MIL-F-8785C)")
        ->check(CLI::IsMember({"none", "light", "moderate", "severe"}));
    c->add_option("--weather-seed", weather_seed, "the gusts' seed (default: the server picks)");
    c->add_option("--cloud-oktas", cloud_oktas,
                  "a cloud layer's coverage in eighths: 0 clear, FEW 1-2, SCT 3-4, BKN 5-7, OVC 8 "
                  "(default 0)");
    c->add_option("--cloud-base-m", cloud_base_m,
                  "the layer's base, m above mean sea level (default 1500)");
    c->add_option("--cloud-tops-m", cloud_tops_m,
                  "the layer's tops, m above mean sea level (default base + 1000)");
  };
  add_weather(create);
  CLI::App* list = session->add_subcommand("list", "list the server's sessions");
  struct Verb {
    const char* name;
    ctl::SessionVerb verb;
    CLI::App* command = nullptr;
  };
  std::vector<Verb> verbs = {{"start", ctl::SessionVerb::kStart},
                             {"pause", ctl::SessionVerb::kPause},
                             {"resume", ctl::SessionVerb::kResume},
                             {"end", ctl::SessionVerb::kEnd}};
  for (Verb& v : verbs) {
    v.command = session->add_subcommand(v.name, std::string(v.name) + " a session");
    v.command->add_option("ID", session_id, "session id")->required();
  }
  CLI::App* status = session->add_subcommand("status", "state, tick and aircraft of a session");
  status->add_option("ID", session_id, "session id")->required();
  CLI::App* rate = session->add_subcommand("snapshot-rate", "change a session's snapshot rate");
  rate->add_option("ID", session_id, "session id")->required();
  rate->add_option("HZ", hz, "snapshots per second, 10..250")->required();

  CLI::App* aircraft =
      app.add_subcommand("aircraft", "freeze, release, reposition or remove an aircraft");
  aircraft->require_subcommand(1);
  CLI::App* freeze = aircraft->add_subcommand("freeze", "hold an aircraft where it is");
  CLI::App* unfreeze = aircraft->add_subcommand("unfreeze", "release a frozen aircraft");
  CLI::App* remove = aircraft->add_subcommand("remove", "take an aircraft out of the session");
  CLI::App* reposition =
      aircraft->add_subcommand("reposition", "put an aircraft straight and level somewhere else");
  for (CLI::App* c : {freeze, unfreeze, remove, reposition}) {
    c->add_option("SESSION", session_id, "session id")->required();
    c->add_option("ENTITY", entity_id, "aircraft (entity) id")->required();
  }
  double north = 0.0, east = 0.0, altitude = 0.0, heading = 0.0, airspeed = 0.0;
  reposition->add_option("--north", north, "metres north of the range origin")->required();
  reposition->add_option("--east", east, "metres east of the range origin")->required();
  reposition->add_option("--altitude", altitude, "metres above mean sea level")->required();
  reposition->add_option("--heading", heading, "degrees clockwise from north")->required();
  reposition->add_option("--airspeed", airspeed, "metres per second")->required();

  CLI::App* target = app.add_subcommand("target", "place or remove gunnery targets");
  target->require_subcommand(1);
  CLI::App* place = target->add_subcommand(
      "place", "place targets: one at a point, or --count N at random within --radius of it");
  TargetOptions target_options;
  place->add_option("SESSION", session_id, "session id")->required();
  place->add_option("--mesh", target_options.mesh, "truck, tank, container, banner, drone, f16 or a range mesh")
      ->required();
  auto* north_opt = place->add_option("--north", target_options.north, "metres north of the range origin");
  auto* east_opt = place->add_option("--east", target_options.east, "metres east of the range origin");
  auto* lat_opt = place->add_option("--lat", target_options.lat, "latitude, degrees (instead of --north/--east)");
  auto* lon_opt = place->add_option("--lon", target_options.lon, "longitude, degrees");
  place->add_option("--altitude", target_options.altitude,
                    "metres above mean sea level (ignored for ground vehicles; default 0)");
  north_opt->needs(east_opt);
  east_opt->needs(north_opt);
  lat_opt->needs(lon_opt);
  lon_opt->needs(lat_opt);
  lat_opt->excludes(north_opt);
  place->add_option("--count", target_options.count, "targets to place at random (default 1)");
  place->add_option("--radius", target_options.radius, "random placement radius, metres");
  place->add_option("--seed", target_options.seed, "random placement seed (default: the server picks)");
  place->add_option("--heading", target_options.heading, "degrees clockwise from north (one target)");
  place->add_option("--health", target_options.health, "hits to destroy (default 30)");
  place->add_option("--path", target_options.path,
                    "a moving target's waypoints relative to where it is placed: N,E,UP;N,E,UP;... metres");
  place->add_option("--speed", target_options.speed, "speed along the path, m/s");
  place->add_flag("--loop", target_options.loop, "drive the path round and round");
  place->add_option("--label", target_options.label, "name shown to the stations");
  CLI::App* remove_target = target->add_subcommand("remove", "take a target off the range");
  remove_target->add_option("SESSION", session_id, "session id")->required();
  remove_target->add_option("ENTITY", entity_id, "target (entity) id")->required();
  CLI::App* weather = app.add_subcommand("weather", "set a session's wind, turbulence and clouds");
  weather->add_option("SESSION", session_id, "session id")->required();
  add_weather(weather);
  CLI::App* score = app.add_subcommand("score", "a session's gunnery scores");
  score->add_option("SESSION", session_id, "session id")->required();

  CLI::App* export_command =
      app.add_subcommand("export", "write a recorded session as Tacview ACMI 2.2 (or .zip.acmi) or as CSV");
  ctl::ExportOptions export_options;
  export_command->add_option("--session", export_options.session, "session id")->required();
  export_command->add_option("--format", export_options.format, "acmi or csv")
      ->required()
      ->check(CLI::IsMember({"acmi", "csv"}));
  export_command->add_option("--out", export_options.out, "the file (acmi) or directory (csv) to write")->required();
  auto* zip_flag = export_command->add_flag("--zip", export_options.zip, "acmi: the compressed .zip.acmi form");

  CLI::App* debrief_command =
      app.add_subcommand("debrief", "a recorded session's scoring table, and with --html a report with pictures");
  ctl::DebriefOptions debrief_options;
  debrief_command->add_option("--session", debrief_options.session, "session id")->required();
  debrief_command->add_option("--html", debrief_options.html_dir,
                              "write the report (index.html, maps, plots) into this new directory");

  if (auto exit_code = sortie::ParseCommandLine(app, argc, argv, "sortie-ctl")) return *exit_code;
  if (debrief_command->parsed()) {
    debrief_options.database = database;
    return ctl::RunDebrief(debrief_options, std::cout, std::cerr);
  }
  if (export_command->parsed()) {
    if (export_options.zip && export_options.format != "acmi") {
      std::cerr << "sortie-ctl: export: " << zip_flag->get_name() << " goes with --format acmi\n";
      return 2;
    }
    export_options.database = database;
    return ctl::RunExport(export_options, std::cout, std::cerr);
  }

  auto endpoint = link::ParseEndpoint(server);
  if (!endpoint) {
    std::cerr << "sortie-ctl: --server: " << endpoint.error().message << "\n";
    return 2;
  }
  v1::Weather weather_request;
  weather_request.set_wind_speed_mps(wind_kt * 1852.0 / 3600.0);
  weather_request.set_wind_from_deg(wind_from);
  weather_request.set_turbulence(turbulence == "light"      ? v1::TURBULENCE_LIGHT
                                 : turbulence == "moderate" ? v1::TURBULENCE_MODERATE
                                 : turbulence == "severe"   ? v1::TURBULENCE_SEVERE
                                                            : v1::TURBULENCE_NONE);
  weather_request.set_seed(weather_seed);
  if (cloud_oktas > 0) {
    weather_request.set_cloud_coverage_oktas(cloud_oktas);
    weather_request.set_cloud_base_m(cloud_base_m);
    weather_request.set_cloud_tops_m(cloud_tops_m.value_or(cloud_base_m + 1000.0));
  }
  v1::CreateSession create_request;
  if (create->parsed()) {
    create_request.set_control_mode(control_mode == "assisted" ? v1::CONTROL_MODE_ASSISTED : v1::CONTROL_MODE_NORMAL);
    create_request.set_spawn_in_air(spawn_in_air);
    // Only a weather given here overrides the range's default.
    for (const char* option : {"--wind-kt", "--wind-from", "--turbulence", "--weather-seed",
                               "--cloud-oktas", "--cloud-base-m", "--cloud-tops-m"})
      if (create->count(option) > 0) *create_request.mutable_weather() = weather_request;
    create_request.set_name(name);
    create_request.set_join_code(join_code);
    create_request.set_snapshot_rate_hz(snapshot_rate);
    create_request.set_sample_rate_hz(sample_rate);
    create_request.set_spawn_altitude_m(spawn_altitude);
    create_request.set_spawn_airspeed_mps(spawn_airspeed);
    create_request.set_crash_policy(crash_policy == "remove"    ? v1::CRASH_POLICY_REMOVE
                                    : crash_policy == "respawn" ? v1::CRASH_POLICY_RESPAWN
                                                                : v1::CRASH_POLICY_UNSPECIFIED);
    if (!origin.empty()) {
      auto g = ParseOrigin(origin);
      if (!g) {
        std::cerr << "sortie-ctl: " << g.error().message << "\n";
        return 2;
      }
      *create_request.mutable_range_origin() = *g;
    }
  }

  boost::asio::io_context io;
  const auto token_source = [&]() -> std::expected<std::string, Error> {
    if (token_opt->count()) return token;
    auto read = ReadToken(TokenPathFor(database));
    if (!read) return std::unexpected(read.error().WithContext("pass --token or --db"));
    return read;
  };
  ctl::Controller controller(io, *endpoint, token_source, std::cout, std::cerr);

  if (create->parsed()) return controller.CreateSession(create_request);
  if (list->parsed()) return controller.ListSessions();
  for (const Verb& v : verbs)
    if (v.command->parsed()) return controller.ChangeSession(session_id, v.verb);
  if (status->parsed()) return controller.Status(session_id);
  if (rate->parsed()) return controller.SetSnapshotRate(session_id, hz);
  if (freeze->parsed()) return controller.Freeze(session_id, entity_id, true);
  if (unfreeze->parsed()) return controller.Freeze(session_id, entity_id, false);
  if (remove->parsed()) return controller.Remove(session_id, entity_id);
  if (reposition->parsed()) {
    v1::InstructorCommand::Reposition where;
    where.set_entity_id(entity_id);
    where.set_north_m(north);
    where.set_east_m(east);
    where.set_altitude_m(altitude);
    where.set_heading_deg(heading);
    where.set_airspeed_mps(airspeed);
    return controller.Reposition(session_id, where);
  }
  if (place->parsed()) {
    auto placement = MakePlacement(target_options);
    if (!placement) {
      std::cerr << "sortie-ctl: " << placement.error().message << "\n";
      return 2;
    }
    return controller.PlaceTargets(session_id, *placement);
  }
  if (remove_target->parsed()) return controller.RemoveTarget(session_id, entity_id);
  if (score->parsed()) return controller.Scores(session_id);
  if (weather->parsed()) return controller.SetWeather(session_id, weather_request);
  std::cerr << "sortie-ctl: no command given\n" << app.help();
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  // Library code does not throw; this catches what the standard library or CLI11 might
  // (std::bad_alloc, a misconfigured option) so the exit is still a one-line error.
  try {
    return Run(argc, argv);
  } catch (const std::exception& e) {
    std::cerr << "sortie-ctl: internal error: " << e.what() << "\n";
    return 1;
  }
}
