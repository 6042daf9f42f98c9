// A motion platform's controller (or another program: FlyPT Mover, a visualiser) reached
// by UDP: one datagram per frame of a CommandFormat, sent with Boost.Asio. One thread (the
// motion loop) calls it; it owns its socket and closes it, sending the stop string, when
// destroyed. The host is resolved once, at Open; the socket is non-blocking, so a full
// send buffer drops the frame (counted) rather than waiting.
#pragma once

#include <cstdint>
#include <expected>
#include <memory>
#include <string>

#include "client/motion/command_format.h"
#include "client/motion/command_sink.h"

namespace sortie::motion {

struct UdpOptions {
  std::string host = "127.0.0.1";  // a name or an IPv4 address
  std::uint16_t port = 9777;
};

class UdpSink final : public CommandSink {
 public:
  UdpSink(UdpOptions options, CommandFormat format);
  ~UdpSink() override;
  UdpSink(const UdpSink&) = delete;
  UdpSink& operator=(const UdpSink&) = delete;

  // Resolves the host (IPv4) and opens the socket; fails naming host:port.
  std::expected<void, Error> Open() override;
  std::expected<void, Error> Write(const SinkFrame& frame) override;
  std::expected<void, Error> Close() override;
  std::expected<void, Error> Reopen() override;

  bool IsOpen() const override;
  bool Broken() const override { return broken_; }
  const std::string& Name() const override { return name_; }
  const SinkStats& Stats() const override { return stats_; }

 private:
  struct Socket;  // the io_context, the socket and the resolved endpoint
  std::expected<void, Error> Send(const std::uint8_t* data, std::size_t size, bool frame);

  UdpOptions options_;
  CommandFormat format_;
  std::string name_;
  std::unique_ptr<Socket> socket_;
  FrameBuffer buffer_{};
  SinkStats stats_;
  bool broken_ = false;
};

}  // namespace sortie::motion
