// UdpSink to a socket bound on 127.0.0.1 (port 0): each frame is one datagram whose
// FlyPT-style text parses back to the commanded values; start and stop strings are
// datagrams of their own.
#include "client/motion/udp_sink.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <poll.h>

#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/udp.hpp>
#include <string>
#include <vector>

namespace sortie::motion {
namespace {

namespace asio = boost::asio;
using asio::ip::udp;
using ::testing::HasSubstr;

class Receiver {
 public:
  Receiver() {
    socket_.open(udp::v4());
    socket_.bind(udp::endpoint(asio::ip::make_address_v4("127.0.0.1"), 0));
    socket_.non_blocking(true);
  }
  std::uint16_t Port() const { return socket_.local_endpoint().port(); }
  // The next datagram, waiting at most 5 s (a failure bound, not a speed); empty if none.
  std::string Next() {
    pollfd p{socket_.native_handle(), POLLIN, 0};
    if (::poll(&p, 1, 5000) <= 0) return {};
    char data[1500];
    boost::system::error_code ec;
    const std::size_t n = socket_.receive(asio::buffer(data), 0, ec);
    return ec ? std::string() : std::string(data, n);
  }

 private:
  asio::io_context io_;
  udp::socket socket_{io_};
};

std::vector<unsigned> DecodeSemicolons(const std::string& text) {
  std::vector<unsigned> values;
  std::size_t start = 0;
  for (std::size_t semi; (semi = text.find(';', start)) != std::string::npos; start = semi + 1)
    values.push_back(static_cast<unsigned>(std::stoul(text.substr(start, semi - start))));
  EXPECT_EQ(start, text.size());
  return values;
}

TEST(UdpSink, EachFrameIsADatagramOfDecimalText) {
  Receiver receiver;
  auto spec = PresetSpec("flypt-udp");
  spec->start = "START";
  spec->stop = "STOP";
  UdpSink sink(UdpOptions{"127.0.0.1", receiver.Port()}, *CommandFormat::Parse(*spec));
  ASSERT_TRUE(sink.Open());
  EXPECT_EQ(sink.Name(), "udp 127.0.0.1:" + std::to_string(receiver.Port()) + " (flypt-udp)");
  EXPECT_EQ(receiver.Next(), "START");

  SinkFrame f;
  f.actuators.count = 6;
  for (std::size_t i = 0; i < 6; ++i) {
    f.range[i] = {0.4, 0.6};  // metres of leg length
    f.actuators.value[i] = 0.4 + 0.2 * static_cast<double>(i) / 5.0;
  }
  ASSERT_TRUE(sink.Write(f));
  const std::vector<unsigned> expected{0, 819, 1638, 2457, 3276, 4095};
  EXPECT_EQ(DecodeSemicolons(receiver.Next()), expected);
  f.actuators.value[0] = 0.5;
  ASSERT_TRUE(sink.Write(f));
  EXPECT_EQ(DecodeSemicolons(receiver.Next())[0], 2048u);
  EXPECT_EQ(sink.Stats().frames_written, 2u);

  ASSERT_TRUE(sink.Close());
  EXPECT_EQ(receiver.Next(), "STOP");
  const auto closed = sink.Write(f);
  ASSERT_FALSE(closed);
  EXPECT_THAT(closed.error().message, HasSubstr("not open"));
}

TEST(UdpSink, ReopensToTheSamePeer) {
  Receiver receiver;
  UdpSink sink(UdpOptions{"localhost", receiver.Port()},
               *CommandFormat::Parse(*PresetSpec("text", 2)));
  ASSERT_TRUE(sink.Open());
  ASSERT_TRUE(sink.Reopen());
  SinkFrame f;
  f.actuators.count = 2;
  f.actuators.value = {1.0, 0.0};
  ASSERT_TRUE(sink.Write(f));
  EXPECT_EQ(receiver.Next(), "4095;0;");
}

}  // namespace
}  // namespace sortie::motion
