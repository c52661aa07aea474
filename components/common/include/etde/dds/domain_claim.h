// A DDS domain id that this process holds alone on this machine. Tests, benchmarks and demos run
// side by side (several engineers, ctest -j, a soak beside a test run); two of them in the same
// domain hear each other's frames and reports, so an id picked at random or from a hash is not
// enough. An id is claimed with an exclusive flock(2) on /tmp/etde-domains/<id>.lock (network
// namespaces share /tmp, so the claim holds across the multi-host labs too); an id whose Cyclone
// discovery ports are bound (a participant started without a claim) is skipped. The kernel drops
// the lock with the process, so a killed test never keeps an id taken; tools/demo/run-demo claims
// its id the same way with flock(1).
#pragma once

#include <string>

namespace etde::dds {

class DomainClaim {
 public:
  // Ids Cyclone's default port mapping allows on one machine (7400 + 250 × id < 65536) less the
  // deployment's own (0, deploy/README.md) and the top two, kept for a tether domain id + 1.
  static constexpr int kFirst = 1;
  static constexpr int kLast = 230;

  // Claims `preferred` (in kFirst..kLast), or the next free id after it, cycling, skipping ids
  // with a participant running; `lock_dir` holds the lock files. Throws DdsError when every id is
  // taken.
  explicit DomainClaim(int preferred, const std::string& lock_dir = "/tmp/etde-domains");
  ~DomainClaim();
  DomainClaim(const DomainClaim&) = delete;
  DomainClaim& operator=(const DomainClaim&) = delete;

  int id() const { return id_; }

 private:
  int fd_ = -1;
  int id_ = 0;
  std::string path_;
};

}  // namespace etde::dds
