#include "etde/dds/loopback_config.h"

#include <cstdlib>

namespace etde::dds {

LoopbackConfig ChooseLoopbackConfig(const std::string& deploy_dir) {
  LoopbackConfig c;
  // deploy/socket-buffers is the one check of net.core.rmem_max (raises it when root).
  const std::string check = "'" + deploy_dir + "/socket-buffers' --quiet";
  if (std::system(check.c_str()) == 0) {
    c.uri = "file://" + deploy_dir + "/cyclonedds-loopback.xml";
    c.full = true;
  } else {
    c.uri = "file://" + deploy_dir + "/cyclonedds-loopback-nomin.xml";
    c.warning =
        "net.core.rmem_max is below the 32 MiB receive buffer the loopback profile "
        "demands and could not be raised (not root?): using "
        "cyclonedds-loopback-nomin.xml; full frames at 30 Hz may stall in retransmits. "
        "Fix: sudo sysctl -w net.core.rmem_max=67108864";
  }
  return c;
}

}  // namespace etde::dds
