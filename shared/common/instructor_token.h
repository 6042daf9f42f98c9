// Where the instructor token lives and how to read it: the server generates it beside
// its database (<database>.token, mode 0600) and the instructor's tools on the same
// machine (sortie-ctl, sortie-bot) read it from there. Shared by server and clients so
// both agree on the path and the format (one line, surrounding blanks ignored). Pure
// file reads; any thread may call these; results are owned by the caller.
#pragma once

#include <cerrno>
#include <cstring>
#include <expected>
#include <filesystem>
#include <fstream>
#include <string>

#include "shared/common/error.h"

namespace sortie {

// <database>.token
inline std::filesystem::path TokenPathFor(const std::filesystem::path& database) {
  std::filesystem::path path = database;
  path += ".token";
  return path;
}

// Reads an existing token file: its first line without trailing blanks or CR. Fails
// naming the file if it cannot be read or the token is empty.
inline std::expected<std::string, Error> ReadToken(const std::filesystem::path& token_file) {
  std::ifstream in(token_file);
  if (!in)
    return std::unexpected(
        Error{token_file.string() + ": cannot read the instructor token: " + std::strerror(errno)});
  std::string token;
  std::getline(in, token);
  while (!token.empty() && (token.back() == '\r' || token.back() == ' ')) token.pop_back();
  if (token.empty())
    return std::unexpected(Error{token_file.string() + ": the instructor token file is empty"});
  return token;
}

}  // namespace sortie
