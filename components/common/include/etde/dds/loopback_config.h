// Picks the Cyclone profile for a run on this machine (deploy/README.md): the loopback profile
// demands a 32 MiB socket receive buffer (`min`), which the kernel grants only up to
// net.core.rmem_max. When that is smaller, we try `sysctl -w net.core.rmem_max=67108864` (works
// as root), else fall back to the profile without `min` and say why.
#pragma once

#include <string>

namespace etde::dds {

struct LoopbackConfig {
  std::string uri;      // file://... for CYCLONEDDS_URI
  bool full = false;    // the `min` profile (large frames at 30 Hz without retransmit storms)
  std::string warning;  // non-empty when falling back
};

inline constexpr long kRequiredRmemMax = 32L << 20;  // the profile's SocketReceiveBufferSize min
inline constexpr long kRaisedRmemMax = 64L << 20;    // what we raise net.core.rmem_max to

LoopbackConfig ChooseLoopbackConfig(const std::string& deploy_dir);

}  // namespace etde::dds
