// The server's configuration: defaults, a TOML file, flags over the file, and errors
// that name the flag or the file's line.
#include "server/net/server_config.h"

#include <fstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "tests/support/server_process.h"

namespace sortie::server {
namespace {

using ::testing::HasSubstr;

std::expected<ServerConfig, Error> Parse(std::vector<std::string> args) {
  args.insert(args.begin(), "sortie-server");
  std::vector<const char*> argv;
  for (const std::string& a : args) argv.push_back(a.c_str());
  return ParseServerConfig(static_cast<int>(argv.size()), argv.data());
}

TEST(ServerConfig, DefaultsAreSafe) {
  const auto config = Parse({});
  ASSERT_TRUE(config.has_value()) << config.error().message;
  EXPECT_EQ(config->server.listen_address, "127.0.0.1");  // loopback unless asked
  EXPECT_EQ(config->server.port, 47800);
  EXPECT_EQ(config->database, "sortie.db");
  EXPECT_EQ(config->server.limits.max_frame_bytes, 65536u);
  EXPECT_TRUE(config->server.instructor_token.empty());  // read from or generated into <db>.token
}

TEST(ServerConfig, FileValuesAndFlagsOverThem) {
  const auto dir = testing::UniqueTestDirectory(::testing::TempDir(), "server-config");
  const auto file = dir / "range.toml";
  std::ofstream(file) << "listen = \"0.0.0.0\"\nport = 5000\ndatabase = \"range.db\"\nmax_frame_bytes = 4096\n"
                         "heartbeat_timeout_ms = 2500\nlog_level = \"debug\"\n[origin]\nlatitude_deg = 36.2\n"
                         "longitude_deg = -115.0\naltitude_m = 570.0\n";
  const auto config = Parse({"--config", file.string(), "--port", "6000"});
  ASSERT_TRUE(config.has_value()) << config.error().message;
  EXPECT_EQ(config->server.listen_address, "0.0.0.0");
  EXPECT_EQ(config->server.port, 6000);  // the flag wins
  EXPECT_EQ(config->database, "range.db");
  EXPECT_EQ(config->server.limits.max_frame_bytes, 4096u);
  EXPECT_EQ(config->server.heartbeat_timeout.count(), 2500);
  EXPECT_EQ(config->log_level, "debug");
  EXPECT_DOUBLE_EQ(config->server.default_origin.latitude_deg, 36.2);
  EXPECT_DOUBLE_EQ(config->server.default_origin.altitude_m, 570.0);
}

TEST(ServerConfig, BadInputIsNamed) {
  const auto dir = testing::UniqueTestDirectory(::testing::TempDir(), "server-config-bad");
  const auto broken = dir / "broken.toml";
  std::ofstream(broken) << "port = 5000\nlisten = \n";
  EXPECT_THAT(Parse({"--config", broken.string()}).error().message, HasSubstr("broken.toml:2"));
  const auto wrong_type = dir / "wrong.toml";
  std::ofstream(wrong_type) << "port = \"high\"\n";
  EXPECT_THAT(Parse({"--config", wrong_type.string()}).error().message, HasSubstr("wrong.toml:1: key 'port'"));
  EXPECT_THAT(Parse({"--config", (dir / "missing.toml").string()}).error().message, HasSubstr("missing.toml"));
  EXPECT_THAT(Parse({"--max-frame-bytes", "10"}).error().message, HasSubstr("--max-frame-bytes"));
  EXPECT_THAT(Parse({"--port", "70000"}).error().message, HasSubstr("--port"));
  EXPECT_THAT(Parse({"--log-level", "loud"}).error().message, HasSubstr("--log-level"));
  EXPECT_THAT(Parse({"--bogus"}).error().message, HasSubstr("--bogus"));
  const auto origin = dir / "origin.toml";
  std::ofstream(origin) << "[origin]\nlatitude_deg = 95.0\n";
  EXPECT_THAT(Parse({"--config", origin.string()}).error().message, HasSubstr("origin"));
}

}  // namespace
}  // namespace sortie::server
