#include "etde/dds/signals.h"

#include <atomic>
#include <csignal>

namespace etde::dds {
namespace {

std::atomic<bool> g_stop{false};  // the one process-wide flag a signal handler may touch

extern "C" void OnStopSignal(int) {
  g_stop.store(true);
}

}  // namespace

void InstallStopHandlers() {
  struct sigaction sa = {};
  sa.sa_handler = OnStopSignal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  std::signal(SIGPIPE, SIG_IGN);
}

bool StopRequested() {
  return g_stop.load();
}
void RequestStop() {
  g_stop.store(true);
}

}  // namespace etde::dds
