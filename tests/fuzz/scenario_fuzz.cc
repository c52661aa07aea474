// A simulator scenario file (config/scenarios) through LoadScenario. Any bytes either make it
// throw ConfigError or give a scenario that CheckScenario accepts.
#include "etde/io/errors.h"
#include "etde/sim/scenario.h"
#include "fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::filesystem::path file = etde::fuzz::WriteScratch("scenario.yaml", data, size);
  try {
    const etde::sim::Scenario scenario = etde::sim::LoadScenario(file);
    ETDE_FUZZ_CHECK(etde::sim::CheckScenario(scenario).empty());
  } catch (const etde::io::ConfigError&) {
  }
  return 0;
}
