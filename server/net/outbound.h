// What the simulation thread hands the network thread after a tick: encoded frames
// for single connections, for every member of a session, and membership changes. The
// frames are immutable and shared: one encoding, sent to many.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "server/net/inbound.h"

namespace sortie::server {

using Frame = std::shared_ptr<const std::string>;

struct Outbound {
  struct Reply {
    ConnectionId connection = 0;
    Frame frame;
    bool close_after = false;  // a fatal error: close once it is sent
  };
  struct Membership {
    ConnectionId connection = 0;
    range::SessionId session = 0;  // 0: the connection left its session
    range::EntityId entity = 0;    // the trainee's aircraft, else 0
  };
  struct Broadcast {
    range::SessionId session = 0;
    Frame frame;
    bool snapshot = false;          // replaceable: a newer snapshot supersedes an unsent one
    bool instructors_only = false;
  };

  // Applied in this order: replies, memberships, broadcasts, own states (a Joined reply
  // precedes the first snapshot a new member receives).
  std::vector<Reply> replies;
  std::vector<Membership> memberships;
  std::vector<Broadcast> broadcasts;
  // Each trainee's own vehicle state, after the broadcasts (it follows its snapshot).
  std::vector<Reply> own_states;
  // The session list for Welcome and ListSessions, when it changed.
  std::shared_ptr<const std::vector<v1::SessionSummary>> summaries;

  bool Empty() const {
    return replies.empty() && memberships.empty() && broadcasts.empty() && own_states.empty() && !summaries;
  }
};

}  // namespace sortie::server
