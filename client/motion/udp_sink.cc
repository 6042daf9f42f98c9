#include "client/motion/udp_sink.h"

#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/udp.hpp>
#include <utility>

namespace sortie::motion {

namespace asio = boost::asio;
using asio::ip::udp;

struct UdpSink::Socket {
  asio::io_context io;
  udp::socket socket{io};
  udp::endpoint peer;
};

UdpSink::UdpSink(UdpOptions options, CommandFormat format)
    : options_(std::move(options)),
      format_(std::move(format)),
      name_("udp " + options_.host + ":" + std::to_string(options_.port) + " (" +
            format_.Spec().name + ")"),
      socket_(std::make_unique<Socket>()) {}

UdpSink::~UdpSink() { (void)Close(); }

bool UdpSink::IsOpen() const { return socket_->socket.is_open(); }

std::expected<void, Error> UdpSink::Open() {
  boost::system::error_code ec;
  udp::resolver resolver(socket_->io);
  const auto endpoints =
      resolver.resolve(udp::v4(), options_.host, std::to_string(options_.port), ec);
  if (ec || endpoints.empty())
    return std::unexpected(
        Error{name_ + ": cannot resolve: " + (ec ? ec.message() : "no IPv4 address")});
  socket_->peer = endpoints.begin()->endpoint();
  if (socket_->socket.open(udp::v4(), ec); ec)
    return std::unexpected(Error{name_ + ": cannot open a socket: " + ec.message()});
  if (socket_->socket.non_blocking(true, ec); ec) {
    boost::system::error_code ignored;
    socket_->socket.close(ignored);
    return std::unexpected(Error{name_ + ": cannot make the socket non-blocking: " + ec.message()});
  }
  broken_ = false;
  if (const auto start = format_.StartBytes(); !start.empty()) {
    if (auto sent = Send(start.data(), start.size(), false); !sent) {
      boost::system::error_code ignored;
      socket_->socket.close(ignored);
      broken_ = false;
      return sent;
    }
  }
  return {};
}

std::expected<void, Error> UdpSink::Send(const std::uint8_t* data, std::size_t size, bool frame) {
  boost::system::error_code ec;
  socket_->socket.send_to(asio::buffer(data, size), socket_->peer, 0, ec);
  if (!ec) {
    if (frame) ++stats_.frames_written;
    return {};
  }
  if (ec == asio::error::would_block || ec == asio::error::try_again ||
      ec == asio::error::no_buffer_space) {
    if (frame) ++stats_.frames_dropped;
    return std::unexpected(Error{name_ + ": send buffer full, frame dropped"});
  }
  ++stats_.write_errors;
  broken_ = true;
  return std::unexpected(Error{name_ + ": send failed: " + ec.message()});
}

std::expected<void, Error> UdpSink::Write(const SinkFrame& frame) {
  if (broken_) return std::unexpected(Error{name_ + ": broken; Reopen() first"});
  if (!IsOpen()) return std::unexpected(Error{name_ + ": not open"});
  const EncodeResult r = format_.Encode(frame, buffer_);
  stats_.clamped_values += r.clamped;
  stats_.non_finite_values += r.non_finite;
  return Send(buffer_.data(), r.size, true);
}

std::expected<void, Error> UdpSink::Close() {
  if (!IsOpen()) return {};
  std::expected<void, Error> result;
  if (const auto stop = format_.StopBytes(); !broken_ && !stop.empty())
    result = Send(stop.data(), stop.size(), false);
  boost::system::error_code ignored;
  socket_->socket.close(ignored);
  return result;
}

std::expected<void, Error> UdpSink::Reopen() {
  boost::system::error_code ignored;
  if (IsOpen()) socket_->socket.close(ignored);
  broken_ = false;
  auto opened = Open();
  if (!opened) broken_ = true;
  return opened;
}

}  // namespace sortie::motion
