// The instructor token: the secret an instructor's Hello must carry. Given in the
// server's configuration, or generated at the first start and stored with mode 0600
// beside the database (<database>.token), where sortie-ctl and sortie-bot on the same
// machine find it. Called at start-up, from the main thread.
#pragma once

#include <expected>
#include <filesystem>
#include <string>

#include "shared/common/error.h"
#include "shared/common/instructor_token.h"

namespace sortie::server {

// TokenPathFor (<database>.token) and ReadToken live in shared/common/instructor_token.h,
// shared with the clients that read the token; named here too for the server's callers.
using sortie::ReadToken;
using sortie::TokenPathFor;

struct TokenResult {
  std::string token;
  bool created = false;  // generated now (print it once)
};

// Reads the token file, or creates it (exclusively, mode 0600) with a new random token.
// Fails naming the file if it cannot be read or written, or if it is empty.
std::expected<TokenResult, Error> LoadOrCreateToken(const std::filesystem::path& token_file);

}  // namespace sortie::server
