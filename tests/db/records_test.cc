// The record helpers: session-state names both ways, and the UTC timestamp format the
// store writes into every *_utc column.
#include "db/records.h"

#include <gtest/gtest.h>

#include <chrono>
#include <regex>
#include <string>

#include "db/store.h"

namespace sortie::db {
namespace {

TEST(SessionStateNames, RoundTripEveryState) {
  const SessionState states[] = {SessionState::kCreated, SessionState::kRunning,
                                 SessionState::kPaused, SessionState::kEnded,
                                 SessionState::kAborted};
  const char* names[] = {"created", "running", "paused", "ended", "aborted"};
  for (int i = 0; i < 5; ++i) {
    EXPECT_STREQ(ToString(states[i]), names[i]);
    SessionState parsed = SessionState::kCreated;
    ASSERT_TRUE(SessionStateFromString(names[i], parsed)) << names[i];
    EXPECT_EQ(parsed, states[i]);
  }
}

TEST(SessionStateNames, UnknownTextIsRejectedAndLeavesTheState) {
  SessionState state = SessionState::kPaused;
  EXPECT_FALSE(SessionStateFromString("Running", state));  // case matters: stored text
  EXPECT_FALSE(SessionStateFromString("", state));
  EXPECT_EQ(state, SessionState::kPaused);
}

TEST(UtcTime, FormatsIso8601WithMilliseconds) {
  using namespace std::chrono;
  const sys_days day = year{2026} / December / 12;
  const auto time = day + hours{7} + minutes{16} + seconds{6} + microseconds{123'999};
  EXPECT_EQ(FormatUtc(time), "2026-12-12T07:16:06.123Z");  // truncated, not rounded
  EXPECT_EQ(FormatUtc(sys_days{year{2027} / January / 1}), "2027-01-01T00:00:00.000Z");
}

TEST(UtcTime, NowHasTheStoredShape) {
  const std::string now = UtcNow();
  EXPECT_TRUE(std::regex_match(now, std::regex(R"(\d{4}-\d\d-\d\dT\d\d:\d\d:\d\d\.\d{3}Z)")))
      << now;
}

}  // namespace
}  // namespace sortie::db
