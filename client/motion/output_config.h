// Where a station's motion platform commands go, read from the `[output]` table of its
// motion configuration, and the sink built from it. Read once at start-up on any thread;
// the OutputConfig is a plain value, and the sink MakeSink returns belongs to the caller
// (the motion loop), unopened.
//
// Schema (keys other than these, or a key of another kind, fail; every error names the
// file and line):
//
//   [output]
//   kind = "serial"        # required: "serial", "udp" or "csv"
//   # The format: a preset by name, or a template of your own (syntax in command_format.h).
//   # One of the two is required for serial and udp; for csv either adds the out columns.
//   format = "smc3"        # smc3, aa55, mini6dof, flypt-udp, text, servo-pulse
//   template = "P<Axis1a><Axis2a>"   # instead of format: needs bits and encoding
//   bits = 10              # 8..16 (with a preset: overrides its depth)
//   encoding = "binary-be" # binary-be, binary-le, decimal, hex (with a preset: overrides)
//   mapping = "normalised" # or "servo-us" (default: the preset's; normalised for a template)
//   axes = 3               # how many actuators a preset sends (default: the preset's)
//   start = "<255><255>S"  # sent once on open (overrides the preset's; default none)
//   stop = "<255><255>E"   # sent once on close
//   # kind = "serial"
//   device = "/dev/ttyUSB0"  # required
//   baud = 500000          # default: the preset's (smc3 500000, others 115200)
//   data_bits = 8          # 5..8, default 8
//   parity = "none"        # none, odd, even; default none
//   stop_bits = 1          # 1, 1.5 or 2; default 1
//   # kind = "udp"
//   host = "127.0.0.1"     # default 127.0.0.1 (a name or an IPv4 address)
//   port = 9777            # default: the preset's (9777)
//   # kind = "csv"
//   path = "motion.csv"    # required; columns in csv_sink.h
//   # RC servos (servo-us mapping): one value for every servo, or an array by actuator
//   # (actuator 1 first, at most 6; servos past its end keep the default)
//   servo_centre_us = 1500     # pulse at the centre angle
//   servo_us_per_deg = 11.11   # pulse change per degree of arm angle (1000 us per 90 deg)
//   servo_centre_deg = 0       # arm angle (the kinematics' convention) held at centre_us
//   servo_reversed = [false, true, false, true, false, true]
//   servo_min_us = 1000        # clamp
//   servo_max_us = 2000
//   # Pose tokens (<Surge> .. <Yaw>, preset mini6dof): half ranges sent as 0..1; a negative
//   # one reverses the axis
//   pose_range_m = [0.1, 0.1, 0.1]     # surge, sway, heave
//   pose_range_deg = [20, 20, 20]      # roll, pitch, yaw
#pragma once

#include <toml++/toml.h>

#include <cstdint>
#include <expected>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>

#include "client/motion/command_format.h"
#include "client/motion/command_sink.h"
#include "client/motion/csv_sink.h"
#include "client/motion/serial_sink.h"
#include "client/motion/udp_sink.h"
#include "shared/common/error.h"

namespace sortie::motion {

enum class SinkKind : std::uint8_t { kSerial, kUdp, kCsv };
const char* ToString(SinkKind kind);

struct OutputConfig {
  SinkKind kind = SinkKind::kCsv;
  std::optional<CommandFormat> format;  // always set for serial and udp
  SerialOptions serial;                 // kind serial
  UdpOptions udp;                       // kind udp
  CsvOptions csv;                       // kind csv
};

// Reads an `[output]` table that came from `file` (for the messages). Fails naming
// file:line and the key: a missing required key, an unknown key or one of another kind,
// a wrong type, a value out of range, an unknown preset, kind or encoding, or a template
// with a bad token.
std::expected<OutputConfig, Error> ReadOutputTable(const toml::table& output,
                                                   const std::string& file);

// Parses `file` and reads its `[output]` table (which must be there).
std::expected<OutputConfig, Error> LoadOutputConfig(const std::filesystem::path& file);

// The sink `config` describes, not yet opened (its Open() reports a missing device).
std::unique_ptr<CommandSink> MakeSink(const OutputConfig& config);

}  // namespace sortie::motion
