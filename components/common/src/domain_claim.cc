#include "etde/dds/domain_claim.h"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "etde/dds/participant.h"

namespace etde::dds {
namespace {

// Locks `path` exclusively without waiting; -1 when another process holds it. The lock file is
// unlinked by its holder on release, so a lock taken on a file that is no longer the one at
// `path` (unlinked between our open and our flock) is not a claim: compare the inodes.
int TryLock(const std::string& path) {
  const int fd = open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0666);
  if (fd < 0) return -1;
  struct stat held {
  }, now{};
  if (flock(fd, LOCK_EX | LOCK_NB) == 0 && fstat(fd, &held) == 0 && stat(path.c_str(), &now) == 0 &&
      held.st_ino == now.st_ino && held.st_dev == now.st_dev)
    return fd;
  close(fd);
  return -1;
}

// The UDP ports bound in this network namespace (/proc/net/udp, udp6: "sl local:PORT ...").
std::set<int> BoundUdpPorts() {
  std::set<int> ports;
  for (const char* table : {"/proc/net/udp", "/proc/net/udp6"}) {
    std::ifstream in(table);
    std::string line;
    std::getline(in, line);  // the header
    while (std::getline(in, line)) {
      std::istringstream fields(line);
      std::string slot, local;
      fields >> slot >> local;
      const std::size_t colon = local.rfind(':');
      if (colon != std::string::npos) ports.insert(std::stoi(local.substr(colon + 1), nullptr, 16));
    }
  }
  return ports;
}

// Whether a participant of `domain` runs here without a claim (a component started by hand, an
// older build): one of the unicast discovery ports of participant indices 0..31 is bound
// (Cyclone's default port mapping 7400 + 250 d + 10 + 2 i; the loopback profile's
// MaxAutoParticipantIndex is 32).
bool DomainInUse(int domain, const std::set<int>& bound) {
  for (int index = 0; index < 32; ++index)
    if (bound.count(7400 + 250 * domain + 10 + 2 * index)) return true;
  return false;
}

}  // namespace

DomainClaim::DomainClaim(int preferred, const std::string& lock_dir) {
  std::error_code ec;
  std::filesystem::create_directories(lock_dir, ec);
  // Everyone's: another user's test may claim ids here too.
  chmod(lock_dir.c_str(), 01777);
  const int count = kLast - kFirst + 1;
  const int start = ((preferred - kFirst) % count + count) % count;
  const std::set<int> bound = BoundUdpPorts();
  for (int i = 0; i < count; ++i) {
    const int id = kFirst + (start + i) % count;
    if (DomainInUse(id, bound)) continue;
    const std::string path = lock_dir + "/" + std::to_string(id) + ".lock";
    const int fd = TryLock(path);
    if (fd < 0) continue;
    fd_ = fd;
    id_ = id;
    path_ = path;
    return;
  }
  throw DdsError("no free DDS domain id: every one of " + std::to_string(kFirst) + ".." +
                 std::to_string(kLast) + " is claimed in " + lock_dir +
                 " or has a participant running (lock files held by running tests or "
                 "benchmarks: `fuser " +
                 lock_dir + "/*.lock` shows which)");
}

DomainClaim::~DomainClaim() {
  if (fd_ < 0) return;
  unlink(path_.c_str());  // while still locked: a later claimer then locks a new file
  close(fd_);
}

}  // namespace etde::dds
