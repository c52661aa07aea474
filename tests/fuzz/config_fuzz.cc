// A configuration file (config/etde.yaml's format) through LoadParams. Any bytes either make it
// throw ConfigError or give parameters that pass CheckParamsConsistency and survive
// DumpParams → LoadParams unchanged.
#include "etde/io/config.h"
#include "fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::filesystem::path file = etde::fuzz::WriteScratch("config.yaml", data, size);
  etde::Params params;
  try {
    params = etde::io::LoadParams(file);
  } catch (const etde::io::ConfigError&) {
    return 0;
  }
  ETDE_FUZZ_CHECK(etde::CheckParamsConsistency(params).empty());
  const std::string dumped = etde::io::DumpParams(params);
  const std::filesystem::path again = etde::fuzz::WriteScratch(
      "again.yaml", reinterpret_cast<const std::uint8_t*>(dumped.data()), dumped.size());
  ETDE_FUZZ_CHECK(etde::io::DumpParams(etde::io::LoadParams(again)) == dumped);
  return 0;
}
