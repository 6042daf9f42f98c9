// sortie-bot's engine: finding the session to fly in, then N scripted pilots, each its
// own connection and aircraft, flying their patterns at a fixed input rate on one
// io_context, and the summary of what they measured.
//
// Threads: everything runs on the thread that calls these functions (they run the
// io_context themselves; nobody else may run it meanwhile). Results are plain values
// owned by the caller.
#pragma once

#include <array>
#include <cstdint>
#include <expected>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "client/bot/circuit.h"
#include "client/bot/pattern.h"
#include "client/link/endpoint.h"
#include "client/link/histogram.h"
#include "client/link/link.h"
#include "shared/common/error.h"
#include "shared/vehicle/registry.h"

namespace sortie::bot {

// Where the pilots go.
struct Target {
  std::uint32_t session_id = 0;
  std::string join_code;
  bool created = false;  // the session was created (and started) for this run
};

struct TargetRequest {
  link::Endpoint server;
  std::optional<std::uint32_t> session_id;  // none: the newest running session
  std::optional<std::string> join_code;     // none: ask the server as an instructor
  // The instructor token, read only if it is needed (to create a session or learn a
  // join code). Null or failing: those steps fail with its error.
  std::function<std::expected<std::string, Error>()> token;
  std::string client_name = "sortie-bot";
  link::LinkOptions link;
};

// Without a session id: the newest (highest id) running session, or a new one created
// and started with the instructor token if none runs. Without a join code: the code as
// an instructor sees it (joins the session as instructor, then leaves). Fails naming the
// step and the server's answer.
std::expected<Target, Error> ResolveTarget(boost::asio::io_context& io,
                                           const TargetRequest& request);

struct FleetOptions {
  link::Endpoint server;
  Target target;
  int count = 1;
  double seconds = 10.0;                // flying time, from the start of the run
  double rate_hz = 100.0;               // inputs per second per pilot
  std::optional<Pattern> pattern;       // none: mixed (pilot k flies kAllPatterns[k % 4])
  std::string callsign_prefix = "BOT";  // pilot k (1-based) is PREFIX-k
  std::uint32_t seed = 20240601;        // random pattern: pilot k uses seed + k
  vehicle::VehicleTypeIndex aircraft = 0;  // every pilot's type (the range's default)
  link::LinkOptions link;
  // After `seconds`: time allowed to leave the session and close.
  double grace_seconds = 3.0;
};

inline constexpr std::size_t kMaxReportedErrors = 5;

struct FleetReport {
  std::uint32_t session_id = 0;
  // As the pilots' Joined said (0 if none joined). A rate changed during the run is
  // not followed: the expected count assumes the rate at join time.
  std::uint32_t snapshot_rate_hz = 0;
  int pilots = 0;
  int connected = 0;  // completed the Hello
  int joined = 0;     // got an aircraft
  int removed = 0;    // aircraft removed while flying (instructor, crash)
  double seconds = 0.0;
  std::uint64_t inputs_sent = 0;
  std::uint64_t inputs_acknowledged = 0;
  std::uint64_t snapshots_received = 0;  // while flying
  std::uint64_t snapshots_expected = 0;  // snapshot rate x time joined, per pilot
  std::uint64_t snapshots_missed = 0;    // per pilot expected - received, never negative
  double worst_pilot_snapshot_fraction = 1.0;  // the lowest received / expected of any pilot
  std::uint64_t bytes_received = 0;
  double bytes_per_second_per_client = 0.0;  // mean over the pilots that connected
  // Gunnery, as the pilots' own last states said (strafe pattern).
  std::uint64_t rounds_fired = 0;
  std::uint64_t hits = 0;
  std::uint64_t targets_destroyed = 0;
  std::uint64_t event_batches_received = 0;
  // Circuits (circuit pattern): pilots stopped on the runway after their landing, and
  // how many pilots were in each leg when the run ended (indexed by CircuitLeg).
  std::uint64_t circuits_landed = 0;
  std::array<std::uint64_t, kCircuitLegCount> circuit_legs_at_end{};
  link::Histogram snapshot_interval_us;
  link::Histogram input_ack_us;
  link::Histogram round_trip_us;
  std::uint64_t errors = 0;
  std::vector<std::string> first_errors;  // at most kMaxReportedErrors, "BOT-2: ..."

  bool Ok() const { return errors == 0 && joined == pilots; }
};

// Flies the fleet for options.seconds (plus at most the grace to leave), returning what
// it measured. Every failure of a pilot (an ErrorReply, a lost connection, malformed
// data, a failed join) is counted in the report, never thrown.
// Pre: options.count >= 1, options.rate_hz > 0, options.seconds > 0.
FleetReport RunFleet(boost::asio::io_context& io, const FleetOptions& options);

// The summary sortie-bot prints: one figure per line ("snapshots: received ...").
std::string FormatReport(const FleetReport& report, const FleetOptions& options);

}  // namespace sortie::bot
