#include "db/records.h"

#include <array>
#include <cstddef>

namespace sortie::db {
namespace {

// Indexed by the enum's value; these are the strings stored in sessions.state, so they
// never change (the schema's CHECK constraint lists them too).
constexpr std::array<const char*, 5> kStateNames = {"created", "running", "paused", "ended",
                                                    "aborted"};

}  // namespace

const char* ToString(SessionState state) {
  const auto index = static_cast<std::size_t>(state);
  return index < kStateNames.size() ? kStateNames[index] : "unknown";
}

bool SessionStateFromString(const std::string& text, SessionState& state) {
  for (std::size_t i = 0; i < kStateNames.size(); ++i) {
    if (text == kStateNames[i]) {
      state = static_cast<SessionState>(i);
      return true;
    }
  }
  return false;
}

}  // namespace sortie::db
