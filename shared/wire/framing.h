// Framing of protocol messages on a byte stream: protobuf's length-delimited encoding
// (a base-128 varint byte count, then the message). The reader is incremental: feed it
// whatever the socket delivered, take out complete frames. One reader per connection,
// used by the connection's thread only; encoding is a pure function.
#pragma once

#include <cstddef>
#include <cstdint>
#include <expected>
#include <optional>
#include <string>
#include <string_view>

#include <google/protobuf/message_lite.h>

namespace sortie::wire {

inline constexpr std::size_t kDefaultMaxFrameBytes = 64 * 1024;

// Serialises `message` as one frame appended to `out`. Fails only if the message does
// not serialise (missing required fields do not exist in proto3, so: never in practice).
bool AppendFrame(const google::protobuf::MessageLite& message, std::string& out);
std::string EncodeFrame(const google::protobuf::MessageLite& message);

enum class FrameError {
  kTooLarge,     // the length prefix exceeds the maximum (the frame is not read)
  kBadLength,    // the length prefix is not a valid varint (more than 5 bytes)
};

const char* Describe(FrameError error);

class FrameReader {
 public:
  explicit FrameReader(std::size_t max_frame_bytes = kDefaultMaxFrameBytes);

  // Appends received bytes.
  void Append(const char* data, std::size_t size);

  // The next complete frame's payload (valid until the next Append or Next call), nothing
  // if more bytes are needed, or an error after which the stream cannot be resynchronised
  // and the connection should be closed.
  std::expected<std::optional<std::string_view>, FrameError> Next();

  std::size_t BufferedBytes() const { return buffer_.size() - consumed_; }

 private:
  std::size_t max_frame_bytes_;
  std::string buffer_;
  std::size_t consumed_ = 0;  // bytes of buffer_ already returned
};

}  // namespace sortie::wire
