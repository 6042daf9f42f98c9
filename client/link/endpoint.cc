#include "client/link/endpoint.h"

#include <charconv>

namespace sortie::link {

std::string Endpoint::ToString() const {
  const bool v6 = host.find(':') != std::string::npos;
  return (v6 ? "[" + host + "]" : host) + ":" + std::to_string(port);
}

std::expected<Endpoint, Error> ParseEndpoint(std::string_view text) {
  const auto fail = [&](const char* why) {
    return std::unexpected(Error{"'" + std::string(text) + "' is not host:port (" + why + ")"});
  };
  Endpoint out;
  std::string_view host = text;
  std::string_view port;
  if (!text.empty() && text.front() == '[') {
    const std::size_t close = text.find(']');
    if (close == std::string_view::npos) return fail("missing ']'");
    host = text.substr(1, close - 1);
    const std::string_view rest = text.substr(close + 1);
    if (!rest.empty()) {
      if (rest.front() != ':') return fail("expected ':' after ']'");
      port = rest.substr(1);
      if (port.empty()) return fail("empty port");
    }
  } else if (const std::size_t colon = text.rfind(':'); colon != std::string_view::npos) {
    if (text.find(':') != colon) return fail("put an IPv6 address in brackets");
    host = text.substr(0, colon);
    port = text.substr(colon + 1);
    if (port.empty()) return fail("empty port");
  }
  if (host.empty()) return fail("empty host");
  out.host = std::string(host);
  if (!port.empty()) {
    unsigned value = 0;
    const auto [end, ec] = std::from_chars(port.data(), port.data() + port.size(), value);
    if (ec != std::errc() || end != port.data() + port.size() || value == 0 || value > 65535)
      return fail("port must be 1..65535");
    out.port = static_cast<std::uint16_t>(value);
  }
  return out;
}

}  // namespace sortie::link
