// The motion loop's record as a CSV file: for a platform that is not there, for plots
// (deploy/plot-motion.sh) and for debriefs. One thread (the motion loop) calls it; it owns
// the file and flushes and closes it when destroyed. Rows are buffered by stdio (64 KiB)
// and reach the disk when the buffer fills and at Close.
//
// Columns (header line first, then one row per frame, comma-separated, '.' decimals):
//   time_s                                 SinkFrame::time_s
//   cmd_surge_m, cmd_sway_m, cmd_heave_m,  the pose the cueing asked for (heave down
//   cmd_roll_rad, cmd_pitch_rad, cmd_yaw_rad  positive, as PlatformPose)
//   sent_surge_m .. sent_yaw_rad           the pose sent, after the limits (same order)
//   act1 .. act6                           actuator values in SI (m or rad); empty past
//                                          the frame's actuator count
//   out1 .. outN                           only with a format: the integer each actuator
//                                          axis of the format is sent as (counts, or us
//                                          for servo-us), N = its highest <AxisNa>
#pragma once

#include <cstdio>
#include <expected>
#include <memory>
#include <optional>
#include <string>

#include "client/motion/command_format.h"
#include "client/motion/command_sink.h"

namespace sortie::motion {

struct CsvOptions {
  std::string path;  // the file; Open truncates it, Reopen appends to it
};

class CsvSink final : public CommandSink {
 public:
  // `format`, if given, adds the out columns (nothing is sent anywhere).
  explicit CsvSink(CsvOptions options, std::optional<CommandFormat> format = std::nullopt);
  ~CsvSink() override;
  CsvSink(const CsvSink&) = delete;
  CsvSink& operator=(const CsvSink&) = delete;

  // Creates (truncates) the file and writes the header; fails naming the path.
  std::expected<void, Error> Open() override;
  std::expected<void, Error> Write(const SinkFrame& frame) override;
  // Flushes and closes; fails naming the path if the data could not be written.
  std::expected<void, Error> Close() override;
  // Appends to the file (the header only if it was never written).
  std::expected<void, Error> Reopen() override;

  bool IsOpen() const override { return file_ != nullptr; }
  bool Broken() const override { return broken_; }
  const std::string& Name() const override { return name_; }
  const SinkStats& Stats() const override { return stats_; }

  // The header line (without its newline) for a format with `out_columns` axes.
  static std::string Header(std::size_t out_columns);

 private:
  struct FileCloser {
    void operator()(std::FILE* f) const { std::fclose(f); }
  };
  std::expected<void, Error> OpenFile(const char* mode);

  CsvOptions options_;
  std::optional<CommandFormat> format_;
  std::string name_;
  std::unique_ptr<char[]> buffer_;  // stdio's buffer: declared first, so it outlives file_
  std::unique_ptr<std::FILE, FileCloser> file_;
  SinkStats stats_;
  bool broken_ = false;
  bool header_written_ = false;
};

}  // namespace sortie::motion
