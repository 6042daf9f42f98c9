#include "client/motion/serial_sink.h"

#include <poll.h>
#include <unistd.h>

#include <algorithm>
#include <boost/asio/io_context.hpp>
#include <boost/asio/serial_port.hpp>
#include <cerrno>
#include <cstring>
#include <utility>

namespace sortie::motion {

namespace asio = boost::asio;

struct SerialSink::Port {
  asio::io_context io;
  asio::serial_port port{io};
};

SerialSink::SerialSink(SerialOptions options, CommandFormat format)
    : options_(std::move(options)),
      format_(std::move(format)),
      name_("serial " + options_.device + " (" + format_.Spec().name + ")"),
      port_(std::make_unique<Port>()) {}

SerialSink::~SerialSink() { (void)Close(); }

bool SerialSink::IsOpen() const { return port_->port.is_open(); }

std::expected<void, Error> SerialSink::Open() {
  boost::system::error_code ec;
  port_->port.open(options_.device, ec);
  if (ec) return std::unexpected(Error{name_ + ": cannot open: " + ec.message()});
  using base = asio::serial_port_base;
  const base::parity::type parity = options_.parity == Parity::kOdd    ? base::parity::odd
                                    : options_.parity == Parity::kEven ? base::parity::even
                                                                       : base::parity::none;
  const base::stop_bits::type stop = options_.stop_bits == StopBits::kTwo ? base::stop_bits::two
                                     : options_.stop_bits == StopBits::kOnePointFive
                                         ? base::stop_bits::onepointfive
                                         : base::stop_bits::one;
  const auto fail = [&](const std::string& what) {
    CloseQuietly();
    return std::unexpected(Error{name_ + ": " + what + ": " + ec.message()});
  };
  if (port_->port.set_option(base::baud_rate(options_.baud), ec); ec)
    return fail("cannot set " + std::to_string(options_.baud) + " baud");
  if (port_->port.set_option(base::character_size(options_.data_bits), ec); ec)
    return fail("cannot set " + std::to_string(options_.data_bits) + " data bits");
  if (port_->port.set_option(base::parity(parity), ec); ec) return fail("cannot set the parity");
  if (port_->port.set_option(base::stop_bits(stop), ec); ec)
    return fail("cannot set the stop bits");
  if (port_->port.set_option(base::flow_control(base::flow_control::none), ec); ec)
    return fail("cannot turn flow control off");
  broken_ = false;
  if (const auto start = format_.StartBytes(); !start.empty()) {
    if (WriteBytes(start) != WriteStatus::kDone) {
      const std::string why = error_.empty() ? "the start string was not accepted" : error_;
      CloseQuietly();
      broken_ = false;
      return std::unexpected(Error{name_ + ": " + why});
    }
  }
  return {};
}

SerialSink::WriteStatus SerialSink::WriteBytes(std::span<const std::uint8_t> bytes) {
  error_.clear();
  const int fd = port_->port.native_handle();
  std::size_t done = 0;
  // Asio opened the descriptor O_NONBLOCK; Asio's own synchronous write would poll without
  // a bound, so write directly.
  for (int attempt = 0; attempt < 2 && done < bytes.size(); ++attempt) {
    const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) {
      if (done == 0) return WriteStatus::kDropped;
    } else if (n < 0) {
      error_ = std::string("write failed: ") + std::strerror(errno);
      return WriteStatus::kFailed;
    } else {
      done += static_cast<std::size_t>(n);
    }
    if (done == bytes.size() || attempt == 1) break;
    // Part of a frame is on the line: give the rest its time on the wire, bounded.
    const double bits_per_byte = 1.0 + options_.data_bits +
                                 (options_.parity == Parity::kNone ? 0 : 1) +
                                 (options_.stop_bits == StopBits::kOne ? 1 : 2);
    const double wire_ms = 2000.0 * static_cast<double>(bytes.size() - done) * bits_per_byte /
                           std::max(1u, options_.baud);
    const int timeout_ms = std::clamp(static_cast<int>(wire_ms) + 1, 2, 20);
    pollfd p{fd, POLLOUT, 0};
    const int ready = ::poll(&p, 1, timeout_ms);
    if (ready > 0 && (p.revents & (POLLERR | POLLHUP | POLLNVAL))) {
      error_ = "write failed: the device hung up";
      return WriteStatus::kFailed;
    }
    if (ready <= 0) break;
  }
  return done == bytes.size() ? WriteStatus::kDone : WriteStatus::kDropped;
}

std::expected<void, Error> SerialSink::Write(const SinkFrame& frame) {
  if (broken_) return std::unexpected(Error{name_ + ": broken (" + error_ + "); Reopen() first"});
  if (!IsOpen()) return std::unexpected(Error{name_ + ": not open"});
  const EncodeResult r = format_.Encode(frame, buffer_);
  stats_.clamped_values += r.clamped;
  stats_.non_finite_values += r.non_finite;
  switch (WriteBytes(std::span<const std::uint8_t>(buffer_.data(), r.size))) {
    case WriteStatus::kDone:
      ++stats_.frames_written;
      return {};
    case WriteStatus::kDropped:
      ++stats_.frames_dropped;
      return std::unexpected(Error{name_ + ": device not keeping up, frame dropped"});
    case WriteStatus::kFailed:
      break;
  }
  ++stats_.write_errors;
  broken_ = true;
  return std::unexpected(Error{name_ + ": " + error_});
}

void SerialSink::CloseQuietly() {
  boost::system::error_code ignored;
  if (port_->port.is_open()) port_->port.close(ignored);
}

std::expected<void, Error> SerialSink::Close() {
  if (!IsOpen()) return {};
  std::expected<void, Error> result;
  if (const auto stop = format_.StopBytes();
      !broken_ && !stop.empty() && WriteBytes(stop) != WriteStatus::kDone)
    result = std::unexpected(
        Error{name_ + ": the stop string was not sent" + (error_.empty() ? "" : ": " + error_)});
  CloseQuietly();
  return result;
}

std::expected<void, Error> SerialSink::Reopen() {
  CloseQuietly();
  broken_ = false;
  auto opened = Open();
  if (!opened) {
    broken_ = true;
    error_ = "the last Reopen() failed";
  }
  return opened;
}

}  // namespace sortie::motion
