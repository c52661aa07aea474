// Every IP datagram of the UDP protocol seen on one interface while a PacketCapture lives, kept
// in memory, so a test can check whether some bytes crossed that interface in plaintext. An
// AF_PACKET socket (needs CAP_NET_RAW: root), in network namespace `netns` (/run/netns/NAME,
// e.g. a deploy/netns-lab host) or this process's own when empty.
#pragma once

#include <atomic>
#include <cstddef>
#include <string>
#include <thread>
#include <vector>

namespace etde::dds::test {

class PacketCapture {
 public:
  PacketCapture(const std::string& netns, const std::string& iface);
  ~PacketCapture() { Stop(); }
  PacketCapture(const PacketCapture&) = delete;
  PacketCapture& operator=(const PacketCapture&) = delete;

  void Stop();
  // Empty once capturing, else why it could not (e.g. not root).
  const std::string& error() const { return error_; }
  std::size_t bytes() const { return data_.size(); }
  std::size_t datagrams() const { return datagrams_; }
  // Whether the `n` bytes at `pattern` occur in what was captured (call after Stop).
  bool Contains(const void* pattern, std::size_t n) const;

 private:
  void Run(std::string netns, std::string iface);
  int fd_ = -1;
  std::string error_;
  std::atomic<bool> ready_{false};
  std::atomic<bool> stop_{false};
  std::thread thread_;
  std::vector<unsigned char> data_;
  std::size_t datagrams_ = 0;
};

}  // namespace etde::dds::test
