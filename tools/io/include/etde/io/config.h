// Loading, overriding and writing the framework's parameters (config/etde.yaml).
#pragma once

#include <filesystem>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "etde/io/errors.h"
#include "etde/io/yaml_param_reader.h"
#include "etde/params.h"

namespace CLI {
class App;
}

namespace etde::io {

// $ETDE_CONFIG when set, else config/etde.yaml under DataDir() (data_dir.h).
std::filesystem::path DefaultConfigPath();

// Loads `file` into Params, starting from the struct defaults (Table 4, §6.1), then applies
// `overrides` ("key.path=value", the CLI's repeated --set) in order, checks every value's type
// and range, and runs CheckParamsConsistency. Throws ConfigError naming the file, line and key:
//   "config/etde.yaml:12: key 'pose.num_points': 3 is out of range (allowed: 6..4096)"
Params LoadParams(const std::filesystem::path& file, std::span<const std::string> overrides = {});

// Applies "key.path=value" overrides to `params` (type and range checked; no consistency check).
void ApplyOverrides(Params& params, std::span<const std::string> overrides);

// Params as YAML: every key, each with a comment giving its meaning, unit and allowed range.
// LoadParams of the output gives back `params` exactly.
std::string DumpParams(const Params& params);

// What the --config and --set options collected; Load() gives the effective Params.
struct ConfigOptions {
  std::filesystem::path file;          // empty: DefaultConfigPath()
  std::vector<std::string> overrides;  // "key.path=value", in command-line order
  Params Load() const { return LoadParams(file.empty() ? DefaultConfigPath() : file, overrides); }
};

// Adds `--config FILE` and `--set KEY=VALUE` (repeatable) to `app`. The returned options are
// filled in when the app parses; the app shares ownership, so they live as long as either.
std::shared_ptr<ConfigOptions> AddConfigOptions(CLI::App& app);

}  // namespace etde::io
