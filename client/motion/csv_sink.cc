#include "client/motion/csv_sink.h"

#include <cerrno>
#include <cstring>
#include <utility>

namespace sortie::motion {
namespace {

constexpr std::size_t kStdioBufferBytes = 64 * 1024;

}  // namespace

CsvSink::CsvSink(CsvOptions options, std::optional<CommandFormat> format)
    : options_(std::move(options)),
      format_(std::move(format)),
      name_("csv " + options_.path + (format_ ? " (" + format_->Spec().name + ")" : "")) {}

CsvSink::~CsvSink() { (void)Close(); }

std::string CsvSink::Header(std::size_t out_columns) {
  std::string h = "time_s";
  for (const char* pose : {"cmd", "sent"})
    for (const char* axis : {"surge_m", "sway_m", "heave_m", "roll_rad", "pitch_rad", "yaw_rad"})
      h += std::string(",") + pose + "_" + axis;
  for (std::size_t i = 1; i <= kMaxActuators; ++i) h += ",act" + std::to_string(i);
  for (std::size_t i = 1; i <= out_columns; ++i) h += ",out" + std::to_string(i);
  return h;
}

std::expected<void, Error> CsvSink::OpenFile(const char* mode) {
  std::FILE* f = std::fopen(options_.path.c_str(), mode);
  if (!f) return std::unexpected(Error{name_ + ": cannot open: " + std::strerror(errno)});
  buffer_ = std::make_unique<char[]>(kStdioBufferBytes);
  std::setvbuf(f, buffer_.get(), _IOFBF, kStdioBufferBytes);
  file_.reset(f);
  broken_ = false;
  if (!header_written_) {
    const std::string header = Header(format_ ? format_->AxisCount() : 0) + "\n";
    if (std::fputs(header.c_str(), file_.get()) < 0) {
      file_.reset();
      return std::unexpected(Error{name_ + ": cannot write: " + std::strerror(errno)});
    }
    header_written_ = true;
  }
  return {};
}

std::expected<void, Error> CsvSink::Open() {
  header_written_ = false;
  return OpenFile("w");
}

std::expected<void, Error> CsvSink::Write(const SinkFrame& frame) {
  if (broken_) return std::unexpected(Error{name_ + ": broken; Reopen() first"});
  if (!file_) return std::unexpected(Error{name_ + ": not open"});
  std::FILE* f = file_.get();
  std::fprintf(f, "%.6f", frame.time_s);
  for (const PlatformPose* p : {&frame.commanded, &frame.sent})
    std::fprintf(f, ",%.9g,%.9g,%.9g,%.9g,%.9g,%.9g", p->position_m.x(), p->position_m.y(),
                 p->position_m.z(), p->roll_rad, p->pitch_rad, p->yaw_rad);
  for (std::size_t i = 0; i < kMaxActuators; ++i) {
    if (i < frame.actuators.count)
      std::fprintf(f, ",%.9g", frame.actuators.value[i]);
    else
      std::fputc(',', f);
  }
  if (format_) {
    EncodeResult counted;
    for (std::size_t i = 0; i < format_->AxisCount(); ++i)
      std::fprintf(f, ",%u", static_cast<unsigned>(format_->ActuatorValue(frame, i, counted)));
    stats_.clamped_values += counted.clamped;
    stats_.non_finite_values += counted.non_finite;
  }
  std::fputc('\n', f);
  if (std::ferror(f)) {
    ++stats_.write_errors;
    broken_ = true;
    return std::unexpected(Error{name_ + ": write failed: " + std::strerror(errno)});
  }
  ++stats_.frames_written;
  return {};
}

std::expected<void, Error> CsvSink::Close() {
  if (!file_) return {};
  const bool failed = std::fflush(file_.get()) != 0 || std::ferror(file_.get());
  const int flush_errno = errno;
  const bool close_failed = std::fclose(file_.release()) != 0;
  if (failed || close_failed)
    return std::unexpected(
        Error{name_ + ": data not written: " + std::strerror(failed ? flush_errno : errno)});
  return {};
}

std::expected<void, Error> CsvSink::Reopen() {
  if (file_) std::fclose(file_.release());
  auto opened = OpenFile("a");
  if (!opened) broken_ = true;
  return opened;
}

}  // namespace sortie::motion
