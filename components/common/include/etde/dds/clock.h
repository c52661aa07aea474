// Wall-clock stamps for the wire (comparable across processes on one host, and across boards
// under PTP/NTP) and a monotonic clock for durations.
#pragma once

#include <cstdint>
#include <ctime>

namespace etde::dds {

inline std::int64_t RealtimeNs() {
  timespec ts;
  clock_gettime(CLOCK_REALTIME, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1000000000 + ts.tv_nsec;
}

inline std::int64_t MonotonicNs() {
  timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1000000000 + ts.tv_nsec;
}

// Sleeps until monotonic time `t_ns` (absolute, so a periodic loop does not drift).
inline void SleepUntilMonotonicNs(std::int64_t t_ns) {
  timespec ts{static_cast<time_t>(t_ns / 1000000000), static_cast<long>(t_ns % 1000000000)};
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) != 0) {
  }
}

}  // namespace etde::dds
