// A data set's embedded files, editable per file name, loaded through the data set's
// own loader: the data tests' way of damaging one file at a time. Header-only.
#pragma once

#include <expected>
#include <map>
#include <span>
#include <string>
#include <string_view>

#include <gtest/gtest.h>

#include "shared/common/embedded_file.h"
#include "shared/common/error.h"

namespace sortie::testing {

// `Load` is the data set's loader, taking a TextSource: LoadF16Data, LoadC172Data.
template <class Data, std::expected<Data, Error> (*Load)(const TextSource&)>
class EditedDataFiles {
 public:
  explicit EditedDataFiles(std::span<const EmbeddedFile> files) {
    for (const EmbeddedFile& f : files) files_[std::string(f.name)] = std::string(f.text);
  }
  std::string& operator[](const std::string& name) { return files_.at(name); }
  void Remove(const std::string& name) { files_.erase(name); }
  std::expected<Data, Error> Loaded() const {
    return Load([this](std::string_view name) -> std::expected<std::string, Error> {
      const auto it = files_.find(std::string(name));
      if (it == files_.end()) return std::unexpected(Error{"no such file"});
      return it->second;
    });
  }
  // The load's error message; a load that succeeds is a test failure (and "").
  std::string LoadError() const {
    const auto loaded = Loaded();
    EXPECT_FALSE(loaded.has_value());
    return loaded ? std::string() : loaded.error().message;
  }

 private:
  std::map<std::string, std::string> files_;
};

// Replaces the first occurrence of `from` in `text`; a test failure if there is none.
inline void ReplaceFirst(std::string& text, const std::string& from, const std::string& to) {
  const size_t at = text.find(from);
  ASSERT_NE(at, std::string::npos) << from;
  text.replace(at, from.size(), to);
}

}  // namespace sortie::testing
