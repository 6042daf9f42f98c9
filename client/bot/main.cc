// sortie-bot: N scripted pilots in one process, each its own connection and aircraft,
// flying a pattern at a fixed input rate for a fixed time, then a summary of what they
// measured (snapshots, intervals, input-to-acknowledgement latency, bytes). Exit codes:
// 0 every pilot flew without an error, 1 a protocol error (an ErrorReply, a lost
// connection, malformed data, no session to fly in), 2 bad usage.
#include <CLI/CLI.hpp>

#include "shared/common/command_line.h"
#include <cctype>
#include <cstdio>
#include <iostream>
#include <string>

#include "client/bot/fleet.h"
#include "shared/common/instructor_token.h"

namespace {

using namespace sortie;

constexpr std::size_t kMaxCallsignLength = 16;  // the server's limit (proto: 1..16 printable)

int Run(int argc, char** argv) {
  CLI::App app{"sortie-bot: scripted pilots that fly a range session and measure the link"};
  std::string server = "127.0.0.1:" + std::to_string(link::kDefaultPort);
  std::uint32_t session_id = 0;
  std::string join_code, pattern_name = "mixed", token, database = "./sortie.db", prefix = "BOT";
  int count = 1;
  double seconds = 10.0, rate_hz = 100.0;
  app.add_option("--server", server, "range server host:port (default 127.0.0.1:47800)");
  auto* session_opt = app.add_option("--session", session_id,
                                     "session id (default: the newest running one, "
                                     "created and started if there is none)");
  auto* code_opt = app.add_option("--join-code", join_code,
                                  "the session's join code (default: asked as instructor)");
  app.add_option("--count", count, "number of pilots, each its own connection and aircraft")
      ->required()
      ->check(CLI::Range(1, 1000));
  app.add_option("--seconds", seconds, "flying time in seconds")
      ->required()
      ->check(CLI::Range(0.1, 86400.0));
  app.add_option("--rate", rate_hz, "inputs per second per pilot (default 100)")
      ->check(CLI::Range(1.0, 1000.0));
  app.add_option("--pattern", pattern_name,
                 "level, orbit, figure-eight, random, strafe (gun runs on the session's targets), "
                 "circuit (take-off, a circuit and a landing on the session's runway) "
                 "or mixed (default mixed: the first four in turn)")
      ->check(CLI::IsMember({"level", "orbit", "figure-eight", "random", "strafe", "circuit", "mixed"}));
  auto* token_opt =
      app.add_option("--token", token, "instructor token (default: read from <db>.token)");
  app.add_option("--db", database,
                 "the server's database; its token is read from <db>.token (default ./sortie.db)");
  app.add_option("--callsign-prefix", prefix, "pilot k flies as PREFIX-k (default BOT)");
  std::string aircraft(vehicle::InfoOf(0).name);
  app.add_option("--aircraft", aircraft, "the pilots' type: " + vehicle::VehicleNames() + " (default " + aircraft + ")");
  if (auto exit_code = sortie::ParseCommandLine(app, argc, argv, "sortie-bot")) return *exit_code;

  const auto type = vehicle::FindVehicleByName(aircraft);
  if (!type) {
    std::cerr << "sortie-bot: --aircraft: '" << aircraft << "' is not a type this build flies (" << vehicle::VehicleNames()
              << ")\n";
    return 2;
  }
  if (pattern_name == "strafe" && !vehicle::InfoOf(*type).armed) {
    std::cerr << "sortie-bot: --pattern strafe: the " << aircraft << " carries no gun\n";
    return 2;
  }
  if (pattern_name == "circuit" && vehicle::InfoOf(*type).circuit.rotate_mps <= 0.0) {
    std::cerr << "sortie-bot: --pattern circuit: the " << aircraft << " has no landing gear to fly a circuit on\n";
    return 2;
  }
  auto endpoint = link::ParseEndpoint(server);
  if (!endpoint) {
    std::cerr << "sortie-bot: --server: " << endpoint.error().message << "\n";
    return 2;
  }
  const std::string longest = prefix + "-" + std::to_string(count);
  bool printable = !prefix.empty();
  for (unsigned char c : prefix) printable = printable && std::isprint(c) != 0 && c != ',';
  if (!printable || longest.size() > kMaxCallsignLength) {
    std::cerr << "sortie-bot: --callsign-prefix: '" << prefix << "' makes callsigns like '"
              << longest << "'; callsigns are 1.." << kMaxCallsignLength
              << " printable characters without commas\n";
    return 2;
  }

  boost::asio::io_context io;
  bot::TargetRequest request;
  request.server = *endpoint;
  if (session_opt->count()) request.session_id = session_id;
  if (code_opt->count()) request.join_code = join_code;
  request.token = [&]() -> std::expected<std::string, Error> {
    if (token_opt->count()) return token;
    auto read = ReadToken(TokenPathFor(database));
    if (!read) return std::unexpected(read.error().WithContext("pass --token or --db"));
    return read;
  };
  auto target = bot::ResolveTarget(io, request);
  if (!target) {
    std::cerr << "sortie-bot: " << target.error().message << "\n";
    return 1;
  }
  if (target->created)
    std::cout << "sortie-bot: created and started session " << target->session_id << " (join code "
              << target->join_code << ")\n";

  bot::FleetOptions options;
  options.server = *endpoint;
  options.target = *target;
  options.count = count;
  options.seconds = seconds;
  options.rate_hz = rate_hz;
  if (pattern_name != "mixed") options.pattern = bot::ParsePattern(pattern_name);
  options.callsign_prefix = prefix;
  options.aircraft = *type;
  const bot::FleetReport report = bot::RunFleet(io, options);
  std::cout << bot::FormatReport(report, options) << std::flush;
  return report.Ok() ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  // Library code does not throw; this catches what the standard library or CLI11 might
  // (std::bad_alloc, a misconfigured option) so the exit is still a one-line error.
  try {
    return Run(argc, argv);
  } catch (const std::exception& e) {
    std::cerr << "sortie-bot: internal error: " << e.what() << "\n";
    return 1;
  }
}
