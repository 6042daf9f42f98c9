// Where a motion platform's commands go: a serial line to its controller, a UDP datagram
// to a controller or another program, or a CSV file when there is no platform. The motion
// loop owns one sink and is the only thread that calls it; a sink owns its device, socket
// or file and closes it (sending the format's stop string) when destroyed.
//
// Every call returns at once: a frame the device cannot take now is dropped and counted,
// never waited for. A sink that loses its device (unplugged, the peer gone, a write error)
// reports Broken() and stays so until Reopen() succeeds; the loop may retry that later.
#pragma once

#include <cstdint>
#include <expected>
#include <string>

#include "client/motion/sink_frame.h"
#include "shared/common/error.h"

namespace sortie::motion {

struct SinkStats {
  std::uint64_t frames_written = 0;     // frames handed whole to the device, socket or file
  std::uint64_t frames_dropped = 0;     // frames the device could not take at once (not keeping up)
  std::uint64_t write_errors = 0;       // failed writes that broke the sink
  std::uint64_t clamped_values = 0;     // values outside their range, sent at the nearest end
  std::uint64_t non_finite_values = 0;  // NaN or infinite values, sent at the centre
};

class CommandSink {
 public:
  virtual ~CommandSink() = default;

  // Opens the device, socket or file and sends the format's start string. Fails naming it
  // (e.g. "serial /dev/ttyUSB0: cannot open: No such file or directory"). Pre: not open.
  virtual std::expected<void, Error> Open() = 0;

  // Sends one frame. Fails when the frame was not delivered: either dropped because the
  // device is not keeping up (the sink stays usable; Broken() is false) or because the
  // device failed (Broken() is true from then on). Pre: Open() succeeded.
  virtual std::expected<void, Error> Write(const SinkFrame& frame) = 0;

  // Sends the format's stop string and closes. Closing a closed or broken sink succeeds
  // without sending anything. The error reports a stop string that could not be sent;
  // the sink is closed either way.
  virtual std::expected<void, Error> Close() = 0;

  // Closes whatever is left of a broken (or open) sink without the stop string, then
  // opens again as Open() does.
  virtual std::expected<void, Error> Reopen() = 0;

  virtual bool IsOpen() const = 0;
  virtual bool Broken() const = 0;
  // For logs: the kind and where, e.g. "serial /dev/ttyUSB0 (smc3)".
  virtual const std::string& Name() const = 0;
  virtual const SinkStats& Stats() const = 0;
};

}  // namespace sortie::motion
