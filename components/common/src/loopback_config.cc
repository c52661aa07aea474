#include "etde/dds/loopback_config.h"

#include <unistd.h>

#include <fstream>

namespace etde::dds {
namespace {

long ReadRmemMax() {
  std::ifstream in("/proc/sys/net/core/rmem_max");
  long v = -1;
  in >> v;
  return in ? v : -1;
}

bool RaiseRmemMax() {
  if (geteuid() != 0) return false;
  std::ofstream out("/proc/sys/net/core/rmem_max");  // what `sysctl -w` writes
  out << kRaisedRmemMax << '\n';
  out.close();
  return static_cast<bool>(out) && ReadRmemMax() >= kRequiredRmemMax;
}

}  // namespace

LoopbackConfig ChooseLoopbackConfig(const std::string& deploy_dir) {
  LoopbackConfig c;
  const long rmem = ReadRmemMax();
  if (rmem >= kRequiredRmemMax || RaiseRmemMax()) {
    c.uri = "file://" + deploy_dir + "/cyclonedds-loopback.xml";
    c.full = true;
  } else {
    c.uri = "file://" + deploy_dir + "/cyclonedds-loopback-nomin.xml";
    c.warning = "net.core.rmem_max is " + std::to_string(rmem) +
                " bytes (< 32 MiB) and could not be raised (not root?): using "
                "cyclonedds-loopback-nomin.xml; full frames at 30 Hz may stall in retransmits. "
                "Fix: sudo sysctl -w net.core.rmem_max=67108864";
  }
  return c;
}

}  // namespace etde::dds
