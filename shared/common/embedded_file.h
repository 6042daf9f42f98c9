// A data file compiled into the binary (see cmake/EmbedFiles.cmake). The text lives in
// static storage for the program's lifetime; any thread may read it.
#pragma once

#include <expected>
#include <functional>
#include <span>
#include <string>
#include <string_view>

#include "shared/common/error.h"

namespace sortie {

struct EmbeddedFile {
  std::string_view name;  // base file name, used in load errors
  std::string_view text;  // whole file content
};

// Where a data loader reads its files from, by base name: the embedded set, a folder, a
// test's edited copies.
using TextSource = std::function<std::expected<std::string, Error>(std::string_view file_name)>;

// The source that reads `files` (static storage) by name.
inline TextSource EmbeddedTextSource(std::span<const EmbeddedFile> files) {
  return [files](std::string_view name) -> std::expected<std::string, Error> {
    for (const EmbeddedFile& file : files)
      if (file.name == name) return std::string(file.text);
    return std::unexpected(Error{"not among the embedded data files"});
  };
}

}  // namespace sortie
