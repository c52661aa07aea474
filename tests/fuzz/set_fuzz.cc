// `--set KEY=VALUE` strings: each line of the input is one override, applied in order to the
// shipped configuration (config/etde.yaml) and, when the first byte is odd, to the shipped
// scenario config/scenarios/ideal.yaml instead. Either ConfigError or a checked result.
#include <string>
#include <vector>

#include "etde/io/config.h"
#include "etde/io/errors.h"
#include "etde/sim/scenario.h"
#include "fuzz_support.h"

#ifndef ETDE_SOURCE_DIR
#error "ETDE_SOURCE_DIR: the source tree (tests/fuzz/CMakeLists.txt defines it)"
#endif

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const bool scenario = (data[0] & 1) != 0;
  std::vector<std::string> overrides;
  std::string line;
  for (std::size_t i = 1; i < size; ++i) {
    if (data[i] == '\n') {
      overrides.push_back(line);
      line.clear();
    } else {
      line += static_cast<char>(data[i]);
    }
  }
  overrides.push_back(line);
  try {
    if (scenario) {
      const etde::sim::Scenario s = etde::sim::LoadScenario(
          std::filesystem::path(ETDE_SOURCE_DIR) / "config/scenarios/ideal.yaml", overrides);
      ETDE_FUZZ_CHECK(etde::sim::CheckScenario(s).empty());
    } else {
      const etde::Params p = etde::io::LoadParams(
          std::filesystem::path(ETDE_SOURCE_DIR) / "config/etde.yaml", overrides);
      ETDE_FUZZ_CHECK(etde::CheckParamsConsistency(p).empty());
    }
  } catch (const etde::io::ConfigError&) {
  }
  return 0;
}
