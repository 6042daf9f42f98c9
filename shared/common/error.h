// The error type of every Sortie function that can fail at load or I/O time, carried in
// std::expected. Any thread may create and pass one; it owns its message.
#pragma once

#include <string>
#include <utility>

namespace sortie {

// A failure a caller can report as it is: the message names the file, line, field or
// peer involved and what was expected there.
struct Error {
  std::string message;

  // Returns a copy whose message is prefixed with `context` (e.g. a file name), so
  // layers can add where without re-wording what.
  [[nodiscard]] Error WithContext(const std::string& context) const {
    return Error{context + ": " + message};
  }
};

inline Error MakeError(std::string message) { return Error{std::move(message)}; }

}  // namespace sortie
