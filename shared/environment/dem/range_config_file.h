// A range's description from its TOML file: the [range] table of the server's
// configuration (the terrain source, the runways, the default weather), so that a
// station given the same file loads the same terrain as the server (their checksums
// then agree). The keys are documented with the server's configuration
// (server/net/server_config.h); an unknown key is an error.
#pragma once

#include <expected>
#include <filesystem>
#include <string>

#include <toml++/toml.h>

#include "shared/common/error.h"
#include "shared/environment/range_config.h"

namespace sortie::environment {

// Reads [range] (already parsed) from `file` into `out`; a relative DEM path is taken
// from the file's folder.
std::expected<void, Error> ReadRangeTable(const toml::table& range, const std::string& file,
                                          RangeEnvironmentConfig& out);

// Parses `file` and reads its [range] table (other tables are not looked at); a file
// without one describes flat ground. Fails naming the file and line.
std::expected<RangeEnvironmentConfig, Error> LoadRangeConfigFile(const std::filesystem::path& file);

}  // namespace sortie::environment
