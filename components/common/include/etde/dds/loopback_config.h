// Picks the Cyclone profile for a run on this machine (deploy/README.md): the loopback profile
// demands a 32 MiB socket receive buffer (`min`), which the kernel grants only up to
// net.core.rmem_max. deploy/socket-buffers checks it and raises it when root; when it cannot,
// the profile without `min` is used and the warning says why.
#pragma once

#include <string>

namespace etde::dds {

struct LoopbackConfig {
  std::string uri;      // file://... for CYCLONEDDS_URI
  bool full = false;    // the `min` profile (large frames at 30 Hz without retransmit storms)
  std::string warning;  // non-empty when falling back
};

// `deploy_dir`: the deploy/ folder (its profiles and socket-buffers).
LoopbackConfig ChooseLoopbackConfig(const std::string& deploy_dir);

}  // namespace etde::dds
