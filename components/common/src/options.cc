#include "etde/dds/options.h"

#include <CLI/CLI.hpp>
#include <cstdlib>
#include <string>

namespace etde::dds {

void AddCommonOptions(CLI::App& app, CommonOptions& options) {
  options.config = io::AddConfigOptions(app);
  app.add_option("--domain", options.domain,
                 "DDS domain id (0..230); default $ETDE_DOMAIN, else CYCLONEDDS_URI's")
      ->check(CLI::Range(0, 230));
  app.add_flag("--qos-table", options.print_qos, "print the QoS table of every topic and exit");
}

int CommonOptions::Domain() const {
  if (domain >= 0) return domain;
  const char* env = std::getenv("ETDE_DOMAIN");
  if (env == nullptr || *env == '\0') return -1;
  char* end = nullptr;
  const long id = std::strtol(env, &end, 10);
  if (*end != '\0' || id < 0 || id > 230) {
    throw io::ConfigError(std::string("ETDE_DOMAIN='") + env +
                          "' is not a domain id in 0..230; unset it or pass --domain");
  }
  return static_cast<int>(id);
}

}  // namespace etde::dds
