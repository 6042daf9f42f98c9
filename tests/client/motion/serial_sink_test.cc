// SerialSink through a real pseudo-terminal pair: the sink opens the slave (by a symlink,
// as udev names USB adapters), the test reads the master and decodes SMC3 packets back
// to the commands. Also: the master closed mid-run (the device gone), the device coming
// back under the same name, a missing device, and a reader that stops reading.
#include "client/motion/serial_sink.h"

#include <fcntl.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <poll.h>
#include <pty.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

namespace sortie::motion {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

// A pseudo-terminal pair; the test keeps the master, the sink opens the slave by name.
struct Pty {
  int master = -1;
  std::string slave_path;
  Pty() {
    int slave = -1;
    char name[128] = {};
    if (::openpty(&master, &slave, name, nullptr, nullptr) != 0) return;
    slave_path = name;
    ::close(slave);  // the sink opens its own
    ::fcntl(master, F_SETFL, ::fcntl(master, F_GETFL) | O_NONBLOCK);
  }
  ~Pty() { CloseMaster(); }
  void CloseMaster() {
    if (master >= 0) ::close(master);
    master = -1;
  }
  // Reads until `count` bytes came, or 5 s without any (a failure bound, not a speed).
  std::vector<std::uint8_t> Read(std::size_t count) const {
    std::vector<std::uint8_t> bytes;
    while (bytes.size() < count) {
      pollfd p{master, POLLIN, 0};
      if (::poll(&p, 1, 5000) <= 0) break;
      std::uint8_t chunk[256];
      const ssize_t n = ::read(master, chunk, std::min(sizeof chunk, count - bytes.size()));
      if (n <= 0) break;
      bytes.insert(bytes.end(), chunk, chunk + n);
    }
    return bytes;
  }
  // Whatever is waiting now.
  std::size_t Drain() const {
    std::size_t total = 0;
    std::uint8_t chunk[4096];
    for (ssize_t n; (n = ::read(master, chunk, sizeof chunk)) > 0;)
      total += static_cast<std::size_t>(n);
    return total;
  }
};

class SerialSinkTest : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string pattern = (fs::path(::testing::TempDir()) / "sortie-serial-XXXXXX").string();
    ASSERT_NE(::mkdtemp(pattern.data()), nullptr);
    dir_ = pattern;
    ASSERT_GE(pty_.master, 0) << "openpty failed";
    fs::create_symlink(pty_.slave_path, Device());
  }
  void TearDown() override {
    std::error_code ignored;
    fs::remove_all(dir_, ignored);
  }
  std::string Device() const { return (dir_ / "ttyMOTION0").string(); }

  static CommandFormat Smc3WithStartStop() {
    auto spec = PresetSpec("smc3");
    spec->start = "[ena]";
    spec->stop = "<255><255>E";
    return *CommandFormat::Parse(*spec);
  }
  static SinkFrame FrameAt(double a, double b, double c) {
    SinkFrame f;
    f.actuators.count = 3;
    f.actuators.value = {a, b, c};
    for (auto& r : f.range) r = {0.0, 1.0};
    return f;
  }
  static std::vector<unsigned> DecodeSmc3(const std::vector<std::uint8_t>& bytes) {
    std::vector<unsigned> values;
    for (std::size_t i = 0; i + 5 <= bytes.size(); i += 5) {
      EXPECT_EQ(bytes[i], '[');
      EXPECT_EQ(bytes[i + 1], 'A' + values.size() % 3);
      EXPECT_EQ(bytes[i + 4], ']');
      values.push_back((unsigned{bytes[i + 2]} << 8) | bytes[i + 3]);
    }
    return values;
  }

  fs::path dir_;
  Pty pty_;
};

TEST_F(SerialSinkTest, FramesArriveOnTheLineAsSmc3Packets) {
  SerialSink sink(SerialOptions{Device(), 500000}, Smc3WithStartStop());
  ASSERT_TRUE(sink.Open());
  EXPECT_EQ(sink.Name(), "serial " + Device() + " (smc3)");
  const auto start = pty_.Read(5);
  EXPECT_EQ(std::string(start.begin(), start.end()), "[ena]");
  for (const SinkFrame& f : {FrameAt(0.0, 0.5, 1.0), FrameAt(0.25, 0.75, 0.1)})
    ASSERT_TRUE(sink.Write(f));
  const std::vector<unsigned> expected{0, 512, 1023, 256, 767, 102};
  EXPECT_EQ(DecodeSmc3(pty_.Read(30)), expected);
  EXPECT_EQ(sink.Stats().frames_written, 2u);
  ASSERT_TRUE(sink.Close());
  EXPECT_FALSE(sink.IsOpen());
  EXPECT_EQ(pty_.Read(3), (std::vector<std::uint8_t>{255, 255, 'E'}));
}

// A pseudo-terminal keeps 8 data bits without parity whatever it is asked, so only the
// stop bits differ from 8N1 here.
TEST_F(SerialSinkTest, LineSettingsOtherThan8N1AreAccepted) {
  SerialSink sink(SerialOptions{Device(), 115200, 8, Parity::kNone, StopBits::kTwo},
                  *CommandFormat::Parse(*PresetSpec("text", 3)));
  ASSERT_TRUE(sink.Open());
  ASSERT_TRUE(sink.Write(FrameAt(0.0, 0.5, 1.0)));
  const auto bytes = pty_.Read(12);
  EXPECT_EQ(std::string(bytes.begin(), bytes.end()), "0;2048;4095;");
}

TEST_F(SerialSinkTest, MasterClosedMidRunBreaksTheSinkUntilTheDeviceIsBack) {
  SerialSink sink(SerialOptions{Device(), 115200}, Smc3WithStartStop());
  ASSERT_TRUE(sink.Open());
  ASSERT_TRUE(sink.Write(FrameAt(0.5, 0.5, 0.5)));
  pty_.CloseMaster();

  const auto failed = sink.Write(FrameAt(0.5, 0.5, 0.5));
  ASSERT_FALSE(failed);
  EXPECT_THAT(failed.error().message, HasSubstr(Device()));
  EXPECT_THAT(failed.error().message, HasSubstr("write failed"));
  EXPECT_TRUE(sink.Broken());
  EXPECT_EQ(sink.Stats().write_errors, 1u);
  const auto again = sink.Write(FrameAt(0.5, 0.5, 0.5));
  ASSERT_FALSE(again);
  EXPECT_THAT(again.error().message, HasSubstr("Reopen()"));
  EXPECT_EQ(sink.Stats().write_errors, 1u);

  // The adapter comes back under the same name (a new pseudo-terminal behind the link).
  Pty back;
  ASSERT_GE(back.master, 0);
  fs::remove(Device());
  fs::create_symlink(back.slave_path, Device());
  ASSERT_TRUE(sink.Reopen());
  EXPECT_FALSE(sink.Broken());
  EXPECT_EQ(back.Read(5), (std::vector<std::uint8_t>{'[', 'e', 'n', 'a', ']'}));
  ASSERT_TRUE(sink.Write(FrameAt(1.0, 0.0, 0.5)));
  EXPECT_EQ(DecodeSmc3(back.Read(15)), (std::vector<unsigned>{1023, 0, 512}));
}

TEST_F(SerialSinkTest, AMissingDeviceIsAnErrorNamingIt) {
  const std::string missing = (dir_ / "ttyUSB9").string();
  SerialSink sink(SerialOptions{missing, 115200}, Smc3WithStartStop());
  const auto opened = sink.Open();
  ASSERT_FALSE(opened);
  EXPECT_THAT(opened.error().message, HasSubstr("serial " + missing));
  EXPECT_THAT(opened.error().message, HasSubstr("cannot open"));
  EXPECT_FALSE(sink.IsOpen());
  EXPECT_FALSE(sink.Write(FrameAt(0.5, 0.5, 0.5)));
  const auto reopened = sink.Reopen();
  ASSERT_FALSE(reopened);
  EXPECT_TRUE(sink.Broken());
}

TEST_F(SerialSinkTest, AReaderThatStopsReadingGetsFramesDroppedNotAStall) {
  SerialSink sink(SerialOptions{Device(), 4000000}, Smc3WithStartStop());
  ASSERT_TRUE(sink.Open());
  // Nobody reads the master: the line's buffers fill and frames are dropped, each Write
  // returning at once (bounded: a pty buffers well under 2 MB).
  bool dropped = false;
  for (int i = 0; i < 140000 && !dropped; ++i) {
    const auto r = sink.Write(FrameAt(0.5, 0.5, 0.5));
    if (!r) {
      EXPECT_THAT(r.error().message, HasSubstr("not keeping up"));
      dropped = true;
    }
  }
  ASSERT_TRUE(dropped);
  EXPECT_FALSE(sink.Broken());
  EXPECT_GE(sink.Stats().frames_dropped, 1u);
  EXPECT_EQ(sink.Stats().write_errors, 0u);
  // Once the reader catches up, frames go through again.
  bool written = false;
  for (int i = 0; i < 1000 && !written; ++i) {
    pty_.Drain();
    pollfd p{pty_.master, POLLIN, 0};
    ::poll(&p, 1, 10);
    written = sink.Write(FrameAt(0.5, 0.5, 0.5)).has_value();
  }
  EXPECT_TRUE(written);
}

}  // namespace
}  // namespace sortie::motion
