// A data file compiled into the binary (see cmake/EmbedFiles.cmake). The text lives in
// static storage for the program's lifetime; any thread may read it.
#pragma once

#include <span>
#include <string_view>

namespace sortie {

struct EmbeddedFile {
  std::string_view name;  // base file name, used in load errors
  std::string_view text;  // whole file content
};

}  // namespace sortie
