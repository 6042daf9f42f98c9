#include "server/net/instructor_token.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <random>
#include <sstream>

namespace sortie::server {

std::expected<TokenResult, Error> LoadOrCreateToken(const std::filesystem::path& file) {
  if (std::filesystem::exists(file)) {
    auto token = ReadToken(file);
    if (!token) return std::unexpected(token.error());
    return TokenResult{*token, false};
  }
  // 128 bits from the system's entropy source, as hex.
  std::random_device entropy;
  std::ostringstream hex;
  for (int i = 0; i < 4; ++i) {
    char part[9];
    std::snprintf(part, sizeof part, "%08x", entropy());
    hex << part;
  }
  const std::string token = hex.str();
  // O_EXCL: two servers starting together cannot both write a token.
  const int fd = ::open(file.c_str(), O_WRONLY | O_CREAT | O_EXCL, S_IRUSR | S_IWUSR);
  if (fd < 0)
    return std::unexpected(Error{file.string() + ": cannot create the instructor token file: " + std::strerror(errno)});
  const std::string line = token + "\n";
  const bool written = ::write(fd, line.data(), line.size()) == static_cast<ssize_t>(line.size());
  ::close(fd);
  if (!written) return std::unexpected(Error{file.string() + ": cannot write the instructor token"});
  return TokenResult{token, true};
}

}  // namespace sortie::server
