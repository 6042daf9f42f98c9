// "host:port" as the client programs take it on their command lines (--server), parsed
// into a host and a port. Pure functions; any thread may call them.
#pragma once

#include <cstdint>
#include <expected>
#include <string>
#include <string_view>

#include "shared/common/error.h"

namespace sortie::link {

inline constexpr std::uint16_t kDefaultPort = 47800;

struct Endpoint {
  std::string host;
  std::uint16_t port = kDefaultPort;

  std::string ToString() const;  // "host:port", IPv6 hosts in brackets
};

// Accepts "host:port", "[v6-address]:port", or a bare host (the default port). Fails,
// quoting the text, on an empty host or a port that is not 1..65535.
std::expected<Endpoint, Error> ParseEndpoint(std::string_view text);

}  // namespace sortie::link
