// Command-line parsing with the conventions every Sortie tool follows: --help prints the
// help and exits 0; any other parse error prints one line "<program>: <what>" naming the
// flag and exits 2. Header-only, for the tools' main functions (it needs CLI11).
#pragma once

#include <iostream>
#include <optional>
#include <string_view>

#include <CLI/CLI.hpp>

namespace sortie {

// Parses argv into `app`. Nothing if the program should go on; else the exit code.
inline std::optional<int> ParseCommandLine(CLI::App& app, int argc, const char* const* argv,
                                           std::string_view program) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help (on the program or a subcommand) is a "successful" parse error: CLI11
    // prints the right help text.
    if (e.get_exit_code() == 0) return app.exit(e);
    std::cerr << program << ": " << e.what() << "\n";
    return 2;
  }
  return std::nullopt;
}

}  // namespace sortie
