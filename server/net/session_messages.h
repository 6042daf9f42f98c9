// The publish side of a session: its World as protocol messages. Session and entity
// descriptions (SessionInfo, EntityInfo), snapshots (one encoding per session, sent to
// every member) and event batches. Called on the simulation thread; what it returns is
// an owned message or an immutable shared frame.
#pragma once

#include <vector>

#include "server/net/outbound.h"
#include "server/range/session.h"
#include "sortie/v1/sortie.pb.h"

namespace sortie::server {

// One frame: the length-delimited encoding of `message`.
Frame EncodeFrame(const v1::ServerMessage& message);

v1::SessionState ToProto(range::SessionState state);

// What does not change every tick about an aircraft or a target.
void DescribeAircraft(const range::Aircraft& aircraft, std::uint32_t max_health, v1::EntityInfo& out);
void DescribeTarget(const range::Target& target, const range::RangeAssets& assets, v1::EntityInfo& out);

// The protocol's Weather as a weather configuration (not yet validated: WindModel::Make
// does that, naming the field); the seed as given (0: the server picks).
environment::WeatherConfig WeatherFromProto(const v1::Weather& weather);
void DescribeWeather(const range::SessionWeather& weather, v1::Weather& out);

// The session as a Joined or SessionInfo reply carries it: configuration, ground,
// entities; the join code only for instructors.
v1::SessionInfo DescribeSession(const range::RangeSession& session, bool with_join_code);

// Snapshots of sessions, reusing one message's memory from encoding to encoding.
class SnapshotEncoder {
 public:
  Frame Encode(const range::RangeSession& session);

 private:
  v1::ServerMessage scratch_;
};

// A trainee's own aircraft, exactly (OwnVehicleState), for its station's prediction.
// One small message per trainee per snapshot; `scratch` keeps its memory between calls.
Frame EncodeOwnState(const range::World& world, const range::Aircraft& aircraft, v1::ServerMessage& scratch);

// A batch of events as two messages: for every member, and for the instructors only
// (recorder failures concern whoever runs the session). A message with no events is
// not to be sent.
struct EventMessages {
  v1::ServerMessage all;
  v1::ServerMessage instructors;
};
EventMessages EncodeEvents(const range::RangeSession& session, const std::vector<range::Event>& events);

}  // namespace sortie::server
