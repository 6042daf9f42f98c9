#include "shared/wire/framing.h"

namespace sortie::wire {

bool AppendFrame(const google::protobuf::MessageLite& message, std::string& out) {
  const std::size_t size = message.ByteSizeLong();
  // Varint of the size, least significant group first.
  std::size_t length = size;
  do {
    unsigned char byte = length & 0x7f;
    length >>= 7;
    if (length != 0) byte |= 0x80;
    out.push_back(static_cast<char>(byte));
  } while (length != 0);
  const std::size_t start = out.size();
  out.resize(start + size);
  return message.SerializeToArray(out.data() + start, static_cast<int>(size));
}

std::string EncodeFrame(const google::protobuf::MessageLite& message) {
  std::string out;
  AppendFrame(message, out);
  return out;
}

const char* Describe(FrameError error) {
  switch (error) {
    case FrameError::kTooLarge: return "frame larger than the maximum";
    case FrameError::kBadLength: return "frame length prefix is not a valid varint";
  }
  return "frame error";
}

FrameReader::FrameReader(std::size_t max_frame_bytes) : max_frame_bytes_(max_frame_bytes) {}

void FrameReader::Append(const char* data, std::size_t size) {
  // Drop what was consumed before growing, so the buffer holds at most one partial
  // frame plus what just arrived.
  if (consumed_ > 0) {
    buffer_.erase(0, consumed_);
    consumed_ = 0;
  }
  buffer_.append(data, size);
}

std::expected<std::optional<std::string_view>, FrameError> FrameReader::Next() {
  std::uint64_t length = 0;
  std::size_t i = consumed_;
  int shift = 0;
  for (;; ++i, shift += 7) {
    if (i == buffer_.size()) return std::optional<std::string_view>{};  // prefix incomplete
    if (shift > 28) return std::unexpected(FrameError::kBadLength);    // beyond 5 bytes
    const auto byte = static_cast<unsigned char>(buffer_[i]);
    length |= static_cast<std::uint64_t>(byte & 0x7f) << shift;
    // Reject as soon as the prefix shows the frame is too large: a peer announcing
    // gigabytes must not make us wait for (or buffer) them.
    if (length > max_frame_bytes_) return std::unexpected(FrameError::kTooLarge);
    if ((byte & 0x80) == 0) break;
  }
  const std::size_t payload = i + 1;
  if (buffer_.size() - payload < length) return std::optional<std::string_view>{};
  consumed_ = payload + static_cast<std::size_t>(length);
  return std::optional<std::string_view>(std::string_view(buffer_).substr(payload, static_cast<std::size_t>(length)));
}

}  // namespace sortie::wire
