// What the network thread hands the simulation thread: decoded, validated requests from
// clients, and notices about connections. Plain values, moved through a queue.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <variant>

#include "server/range/session.h"
#include "shared/common/error.h"
#include "shared/vehicle/registry.h"
#include "sortie/v1/sortie.pb.h"

namespace sortie::server {

using ConnectionId = std::uint64_t;

// Prepared by the trim worker: the session's ground, its weather and every type's
// spawn trim.
struct CreateSessionRequest {
  range::SessionConfig config;
  std::optional<geodesy::RangeOrigin> origin;  // always set: made from config.origin
  range::SessionTerrain terrain;
  range::SpawnPlan spawn;
  range::SessionWeather weather;
};

struct JoinSessionRequest {
  range::SessionId session = 0;
  std::string join_code;
  std::string callsign;
  std::string station_id;
  vehicle::VehicleTypeIndex type = 0;  // trainees: a registered type (checked)
};

struct LeaveSessionRequest {
  range::SessionId session = 0;
};

struct InputRequest {
  range::PilotInput input;  // validated
};

struct ResumeRequest {
  std::string resume_token;
};

struct CommandRequest {
  range::SessionId session = 0;
  v1::InstructorCommand command;  // validated for field ranges
  // SetWeather: the wind model, built (or refused) on the trim worker.
  std::optional<std::expected<range::SessionWeather, Error>> weather = std::nullopt;
};

// A Reposition's trim, back from the trim worker, to apply and acknowledge.
struct RepositionTrimmed {
  range::SessionId session = 0;
  range::EntityId entity = 0;
  std::expected<vehicle::AnyTrimmed, Error> trim = std::unexpected(Error{"not trimmed"});
};

struct ScoresRequest {
  range::SessionId session = 0;
};

struct ConnectionOpened {
  v1::Role role = v1::ROLE_UNSPECIFIED;
  std::string client_name;
};

struct ConnectionClosed {};

// A request the trim worker could not prepare (a weather the wind model refuses): the
// simulation replies with the error.
struct Refused {
  v1::ErrorCode code = v1::ERROR_CODE_INVALID_ARGUMENT;
  std::string message;
};

// A failure the recorder reported (on its own thread), for the instructors.
struct RecorderFailure {
  std::string message;
};

struct Inbound {
  ConnectionId connection = 0;  // 0 for notices not tied to a connection
  std::uint32_t request_id = 0;
  std::variant<ConnectionOpened, ConnectionClosed, CreateSessionRequest, JoinSessionRequest, LeaveSessionRequest,
               InputRequest, ResumeRequest, CommandRequest, RepositionTrimmed, ScoresRequest, Refused, RecorderFailure>
      body;
};

}  // namespace sortie::server
