// Evaluation suites (config/eval/*.yaml, format in config/eval/README.md): a list of cases, each
// a simulator scenario with overrides, seeds and a frame rate, run through the pipeline and
// scored against the simulator's ground truth.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace etde::eval {

struct EvalCase {
  std::string name;                       // unique within the suite (after includes)
  std::string group;                      // name of the suite file that defines the case
  std::string description;                // free text for the table
  std::filesystem::path scenario;         // resolved against the suite file's folder
  std::vector<std::string> scenario_set;  // scenario overrides "key.path=value"
  std::vector<std::string> params_set;    // pipeline overrides, after --config/--set
  std::vector<std::uint64_t> seeds{1};
  std::optional<double> rate_hz;  // default: the pipeline config's camera.rate_hz
  std::optional<double> from_m;   // stations to run between; default the whole run
  std::optional<double> to_m;
};

struct Suite {
  std::string name;
  std::string description;
  std::filesystem::path file;
  bool check_targets = false;     // print the acceptance targets against this suite
  double horizon_margin_m = 0.5;  // H = bands.etde_far_m + this (metrics.h)
  int persistence_frames = 2;
  std::vector<EvalCase> cases;
};

// Reads a suite file, following `include:` lists (paths relative to the including file; the
// includer's own settings win). Throws io::ConfigError "FILE:LINE: key 'K': what" for unknown
// keys, wrong types, missing fields, duplicate case names, include cycles and missing files.
Suite LoadSuite(const std::filesystem::path& file);

// A suite given on the command line: an existing file as it is, else NAME resolved to
// config/eval/NAME.yaml under the data directory (or $ETDE_EVAL_DIR/NAME.yaml when set).
// Throws io::ConfigError naming both places looked at.
std::filesystem::path ResolveSuitePath(std::string_view name_or_path);

// Folder of the suites: $ETDE_EVAL_DIR when set, else config/eval under io::DataDir().
std::filesystem::path SuiteDir();

}  // namespace etde::eval
