// sortie-ctl's commands: each connects to the server as the instructor, makes its
// request(s) through a synchronous Link, prints the outcome (one line, or a table) and
// returns the exit code: 0 done, 1 refused by the server or not reachable. Bad usage
// (exit 2) is main's business. Single-threaded: each command runs the io_context it is
// given until its answer arrives or its bounded timeout passes.
#pragma once

#include <cstdint>
#include <expected>
#include <functional>
#include <iosfwd>
#include <string>

#include "client/link/endpoint.h"
#include "client/link/link.h"
#include "shared/common/error.h"

namespace sortie::ctl {

enum class SessionVerb { kStart, kPause, kResume, kEnd };

class Controller {
 public:
  using TokenSource = std::function<std::expected<std::string, Error>()>;

  // `out` gets results, `err` one-line errors ("sortie-ctl: <what>: <why>"). All
  // references must outlive the controller.
  Controller(boost::asio::io_context& io, link::Endpoint server, TokenSource token,
             std::ostream& out, std::ostream& err, link::LinkOptions options = {});

  int CreateSession(const v1::CreateSession& request);
  int ListSessions();
  int ChangeSession(std::uint32_t session_id, SessionVerb verb);
  // State, tick and every aircraft (callsign, position, altitude, heading, speed, flags)
  // from one snapshot, watched as instructor.
  int Status(std::uint32_t session_id);
  int Freeze(std::uint32_t session_id, std::uint32_t entity_id, bool frozen);
  int Reposition(std::uint32_t session_id, const v1::InstructorCommand::Reposition& where);
  int Remove(std::uint32_t session_id, std::uint32_t entity_id);
  int SetSnapshotRate(std::uint32_t session_id, std::uint32_t hz);
  // Sets a session's wind and turbulence (prints the seed the gusts start from).
  int SetWeather(std::uint32_t session_id, const v1::Weather& weather);
  // Places targets (prints their ids) or removes one.
  int PlaceTargets(std::uint32_t session_id, const v1::InstructorCommand::PlaceTargets& placement);
  int RemoveTarget(std::uint32_t session_id, std::uint32_t entity_id);
  // The session's gunnery scores: per shooter rounds, hits, accuracy, kills and the
  // time from the first round to each kill.
  int Scores(std::uint32_t session_id);

 private:
  // A link that has said Hello: as instructor, or (if `observer_will_do`) as observer
  // when there is no token. Prints the failure (naming `what`) and returns null.
  std::unique_ptr<link::Link> Open(const std::string& what, bool observer_will_do = false);
  int Fail(const std::string& what, const Error& error);
  // Sends `command`, prints `done(ack)` on success.
  int Send(const std::string& what, const v1::InstructorCommand& command,
           const std::function<std::string(const v1::CommandAck&)>& done);

  boost::asio::io_context& io_;
  link::Endpoint server_;
  TokenSource token_;
  std::ostream& out_;
  std::ostream& err_;
  link::LinkOptions options_;
};

// "created", "running", ... as the tables print them.
const char* StateName(v1::SessionState state);

}  // namespace sortie::ctl
