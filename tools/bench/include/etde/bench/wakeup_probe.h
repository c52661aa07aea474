// How long the machine keeps a real-time thread from running: a thread at the highest
// SCHED_FIFO priority (when permitted; else the caller's scheduling) sleeps to the next
// millisecond, again and again, and records how late each wake-up was, like rt-tests'
// cyclictest. Nothing in the pipeline can run sooner than this thread, so a lost frame in an
// interval where the probe was held off for several frame periods is the machine's (a
// hypervisor descheduling the virtual CPU, a non-preemptible kernel section), not the
// pipeline's. The soak prints the probe's figures beside each interval's losses.
#pragma once

#include <atomic>
#include <cstdint>
#include <thread>

namespace etde::bench {

struct WakeupWindow {
  std::uint64_t wakeups = 0;
  std::uint64_t late_10ms = 0;  // wake-ups more than 10 ms late
  double max_late_ms = 0;
};

class WakeupProbe {
 public:
  // Starts the probe thread; `realtime` is false when SCHED_FIFO was not permitted (the probe
  // then measures at the caller's scheduling, which says less).
  WakeupProbe();
  ~WakeupProbe();
  WakeupProbe(const WakeupProbe&) = delete;
  WakeupProbe& operator=(const WakeupProbe&) = delete;

  // The figures since the previous call (or the start), and a new window.
  WakeupWindow TakeWindow();
  bool realtime() const { return realtime_.load(); }

 private:
  void Run();

  std::atomic<bool> stop_{false};
  std::atomic<bool> realtime_{false};
  std::atomic<std::uint64_t> wakeups_{0}, late_10ms_{0};
  std::atomic<std::int64_t> max_late_ns_{0};
  std::thread thread_;
};

}  // namespace etde::bench
