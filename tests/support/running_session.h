// A session created and started on a real server by an instructor's link, for the
// end-to-end tests and the latency program that need one to join. Header-only; one
// thread; the io_context is run by the link's synchronous calls.
#pragma once

#include <cstdint>
#include <expected>
#include <string>

#include "client/link/link.h"
#include "tests/support/server_process.h"

namespace sortie::testing {

// Connects as the instructor (the server's token), creates `create` and starts it.
// Returns the session's id, or what failed.
inline std::expected<std::uint32_t, std::string> StartRunningSession(
    const ServerProcess& server, const v1::CreateSession& create) {
  boost::asio::io_context io;
  link::Link instructor(io);
  if (auto c = instructor.Connect(server.Host(), server.Port()); !c)
    return std::unexpected(c.error().message);
  if (auto h = instructor.Hello({v1::ROLE_INSTRUCTOR, server.Token(), "test-instructor", ""}); !h)
    return std::unexpected(h.error().message);
  auto info = instructor.CreateSession(create);
  if (!info) return std::unexpected(info.error().message);
  v1::InstructorCommand start;
  start.set_session_id(info->session_id());
  start.mutable_start();
  if (auto s = instructor.Command(start); !s) return std::unexpected(s.error().message);
  return info->session_id();
}

}  // namespace sortie::testing
