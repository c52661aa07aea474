#include "packet_capture.h"

#include <arpa/inet.h>
#include <fcntl.h>
#include <linux/if_packet.h>
#include <net/ethernet.h>
#include <net/if.h>
#include <netinet/ip.h>
#include <sched.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstring>

namespace etde::dds::test {

PacketCapture::PacketCapture(const std::string& netns, const std::string& iface) {
  // In a thread of its own: setns moves only the calling thread into the namespace, and the
  // socket stays in the namespace it was made in.
  thread_ = std::thread([this, netns, iface] { Run(netns, iface); });
  while (!ready_) std::this_thread::sleep_for(std::chrono::milliseconds(1));
}

void PacketCapture::Stop() {
  stop_ = true;
  if (thread_.joinable()) thread_.join();
}

bool PacketCapture::Contains(const void* pattern, std::size_t n) const {
  const auto* p = static_cast<const unsigned char*>(pattern);
  return std::search(data_.begin(), data_.end(), p, p + n) != data_.end();
}

void PacketCapture::Run(std::string netns, std::string iface) {
  auto fail = [this](const std::string& what) {
    error_ = what + ": " + std::strerror(errno);
    if (fd_ >= 0) close(fd_);
    fd_ = -1;
    ready_ = true;
  };
  if (!netns.empty()) {
    const int ns = open(("/run/netns/" + netns).c_str(), O_RDONLY);
    if (ns < 0) return fail("/run/netns/" + netns);
    const int rc = setns(ns, CLONE_NEWNET);
    close(ns);
    if (rc != 0) return fail("setns " + netns);
  }
  fd_ = socket(AF_PACKET, SOCK_DGRAM, htons(ETH_P_IP));
  if (fd_ < 0) return fail("AF_PACKET socket");
  const int size = 64 << 20;
  setsockopt(fd_, SOL_SOCKET, SO_RCVBUFFORCE, &size, sizeof size);
  sockaddr_ll addr{};
  addr.sll_family = AF_PACKET;
  addr.sll_protocol = htons(ETH_P_IP);
  addr.sll_ifindex = static_cast<int>(if_nametoindex(iface.c_str()));
  if (addr.sll_ifindex == 0) return fail("interface " + iface);
  if (bind(fd_, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0)
    return fail("binding to " + iface);
  timeval tv{0, 100000};
  setsockopt(fd_, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
  const bool loopback = iface == "lo";
  ready_ = true;
  std::vector<unsigned char> buf(1 << 16);
  while (!stop_) {
    sockaddr_ll from{};
    socklen_t len = sizeof from;
    const ssize_t n =
        recvfrom(fd_, buf.data(), buf.size(), 0, reinterpret_cast<sockaddr*>(&from), &len);
    if (n <= 0) continue;
    if (loopback && from.sll_pkttype == PACKET_OUTGOING) continue;  // lo shows each one twice
    const auto* ip = reinterpret_cast<const iphdr*>(buf.data());
    if (static_cast<std::size_t>(n) < sizeof(iphdr) || ip->protocol != IPPROTO_UDP) continue;
    data_.insert(data_.end(), buf.begin(), buf.begin() + n);
    ++datagrams_;
  }
  close(fd_);
  fd_ = -1;
}

}  // namespace etde::dds::test
