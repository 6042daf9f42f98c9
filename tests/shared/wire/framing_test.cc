// Length-delimited framing on a byte stream: whole, split, batched, oversized, broken.
#include "shared/wire/framing.h"

#include <gtest/gtest.h>

#include "sortie/v1/sortie.pb.h"

namespace sortie::wire {
namespace {

v1::ClientMessage Ping(std::uint64_t t) {
  v1::ClientMessage m;
  m.set_request_id(7);
  m.mutable_ping()->set_client_time_us(t);
  return m;
}

v1::ClientMessage Parse(std::string_view payload) {
  v1::ClientMessage m;
  EXPECT_TRUE(m.ParseFromArray(payload.data(), static_cast<int>(payload.size())));
  return m;
}

TEST(Framing, FramesRoundTripWhenDeliveredByteByByte) {
  std::string stream;
  for (std::uint64_t t = 0; t < 50; ++t) ASSERT_TRUE(AppendFrame(Ping(t * 1'000'003), stream));
  FrameReader reader;
  std::uint64_t next = 0;
  for (char byte : stream) {
    reader.Append(&byte, 1);
    for (;;) {
      auto frame = reader.Next();
      ASSERT_TRUE(frame.has_value());
      if (!*frame) break;
      EXPECT_EQ(Parse(**frame).ping().client_time_us(), next * 1'000'003);
      ++next;
    }
  }
  EXPECT_EQ(next, 50u);
  EXPECT_EQ(reader.BufferedBytes(), 0u);
}

TEST(Framing, SeveralFramesInOneChunkAndAnEmptyMessage) {
  std::string stream = EncodeFrame(Ping(1)) + EncodeFrame(v1::ClientMessage{}) + EncodeFrame(Ping(3));
  FrameReader reader;
  reader.Append(stream.data(), stream.size());
  EXPECT_EQ(Parse(**reader.Next()).ping().client_time_us(), 1u);
  const auto empty = reader.Next();
  ASSERT_TRUE(empty.has_value() && empty->has_value());
  EXPECT_TRUE((*empty)->empty());  // a zero-length frame is a valid (empty) message
  EXPECT_EQ(Parse(**reader.Next()).ping().client_time_us(), 3u);
  EXPECT_FALSE(reader.Next()->has_value());
}

TEST(Framing, OversizedLengthIsRejectedFromThePrefixAlone) {
  // A prefix announcing 1 MiB with a 64 KiB limit: rejected before any payload arrives.
  FrameReader reader(64 * 1024);
  const char prefix[] = {static_cast<char>(0x80), static_cast<char>(0x80), 0x40};  // 1 << 20
  reader.Append(prefix, sizeof prefix);
  const auto frame = reader.Next();
  ASSERT_FALSE(frame.has_value());
  EXPECT_EQ(frame.error(), FrameError::kTooLarge);
  // Exactly at the limit is accepted.
  FrameReader exact(300);
  std::string at_limit = "\xac\x02" + std::string(300, 'x');  // varint 300
  exact.Append(at_limit.data(), at_limit.size());
  ASSERT_TRUE(exact.Next().has_value());
  FrameReader over(299);
  over.Append(at_limit.data(), 2);
  EXPECT_EQ(over.Next().error(), FrameError::kTooLarge);
}

TEST(Framing, OverlongVarintIsMalformed) {
  FrameReader reader(1ull << 40);  // so the length check cannot fire first
  const std::string prefix(6, static_cast<char>(0x80));
  reader.Append(prefix.data(), prefix.size());
  EXPECT_EQ(reader.Next().error(), FrameError::kBadLength);
}

TEST(Framing, TruncatedFrameWaitsForMore) {
  const std::string frame = EncodeFrame(Ping(42));
  FrameReader reader;
  reader.Append(frame.data(), frame.size() - 1);
  const auto partial = reader.Next();
  ASSERT_TRUE(partial.has_value());
  EXPECT_FALSE(partial->has_value());
  reader.Append(frame.data() + frame.size() - 1, 1);
  EXPECT_EQ(Parse(**reader.Next()).ping().client_time_us(), 42u);
}

}  // namespace
}  // namespace sortie::wire
