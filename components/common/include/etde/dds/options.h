// Command-line options every component shares: --config, --set (etde::io), --domain.
// The domain id comes from --domain, else $ETDE_DOMAIN, else CYCLONEDDS_URI's Domain Id
// (default 0). The Cyclone configuration itself (interfaces, buffer sizes) is CYCLONEDDS_URI's.
#pragma once

#include <memory>
#include <string>

#include "etde/io/cli.h"  // ParseCommandLine, for every component's main
#include "etde/io/config.h"
#include "etde/params.h"

namespace CLI {
class App;
}

namespace etde::dds {

struct CommonOptions {
  std::shared_ptr<io::ConfigOptions> config;
  int domain = -1;  // -1: not given on the command line
  bool print_qos = false;

  // Effective domain id (-1 = Cyclone's default domain). Throws io::ConfigError on a bad
  // $ETDE_DOMAIN.
  int Domain() const;
  // Loads the configuration (throws io::ConfigError, exit 2).
  Params LoadParams() const { return config->Load(); }
};

void AddCommonOptions(CLI::App& app, CommonOptions& options);

// Frame period T = 1 / camera.rate_hz; every deadline derives from it (qos.h).
inline double FramePeriod(const Params& params) {
  return 1.0 / params.camera.rate_hz;
}

}  // namespace etde::dds
