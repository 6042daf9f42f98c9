// A motion platform's controller on a serial line (USB-serial adapter, Arduino, a
// pseudo-terminal in tests): frames of a CommandFormat written to a Boost.Asio
// serial_port. One thread (the motion loop) calls it; it owns the port and closes it,
// sending the stop string, when destroyed.
//
// Writes never wait for long: the descriptor is non-blocking, a frame the line cannot take
// at all is dropped and counted ("device not keeping up"), and the rest of a frame the
// line took only part of gets a short bounded wait (about twice its time on the wire at
// the baud rate, at least 2 ms, at most 20 ms) before it too is dropped.
#pragma once

#include <cstdint>
#include <expected>
#include <memory>
#include <span>
#include <string>

#include "client/motion/command_format.h"
#include "client/motion/command_sink.h"

namespace sortie::motion {

enum class Parity : std::uint8_t { kNone, kOdd, kEven };
enum class StopBits : std::uint8_t { kOne, kOnePointFive, kTwo };

struct SerialOptions {
  std::string device;      // e.g. /dev/ttyUSB0, /dev/ttyACM0
  unsigned baud = 115200;  // a rate termios knows (9600 .. 4000000)
  unsigned data_bits = 8;  // 5..8
  Parity parity = Parity::kNone;
  StopBits stop_bits = StopBits::kOne;
};

class SerialSink final : public CommandSink {
 public:
  SerialSink(SerialOptions options, CommandFormat format);
  ~SerialSink() override;
  SerialSink(const SerialSink&) = delete;
  SerialSink& operator=(const SerialSink&) = delete;

  // Fails naming the device: it cannot be opened (missing, busy, no permission) or takes
  // none of the line settings (an unknown baud rate, say).
  std::expected<void, Error> Open() override;
  std::expected<void, Error> Write(const SinkFrame& frame) override;
  std::expected<void, Error> Close() override;
  std::expected<void, Error> Reopen() override;

  bool IsOpen() const override;
  bool Broken() const override { return broken_; }
  const std::string& Name() const override { return name_; }
  const SinkStats& Stats() const override { return stats_; }

 private:
  enum class WriteStatus : std::uint8_t { kDone, kDropped, kFailed };
  // Writes `bytes` with the bounded wait above; on kFailed `error_` holds why.
  WriteStatus WriteBytes(std::span<const std::uint8_t> bytes);
  void CloseQuietly();

  struct Port;  // the io_context and the serial_port (Asio stays out of this header)
  SerialOptions options_;
  CommandFormat format_;
  std::string name_;
  std::unique_ptr<Port> port_;
  FrameBuffer buffer_{};
  SinkStats stats_;
  bool broken_ = false;
  std::string error_;
};

}  // namespace sortie::motion
