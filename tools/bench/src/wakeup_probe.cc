#include "etde/bench/wakeup_probe.h"

#include <pthread.h>
#include <sched.h>
#include <time.h>

namespace etde::bench {
namespace {

constexpr std::int64_t kPeriodNs = 1'000'000;  // 1 ms, as cyclictest's default interval

std::int64_t Now() {
  timespec t{};
  clock_gettime(CLOCK_MONOTONIC, &t);
  return static_cast<std::int64_t>(t.tv_sec) * 1'000'000'000 + t.tv_nsec;
}

}  // namespace

WakeupProbe::WakeupProbe() : thread_([this] { Run(); }) {}

WakeupProbe::~WakeupProbe() {
  stop_ = true;
  thread_.join();
}

void WakeupProbe::Run() {
  sched_param param{};
  param.sched_priority = sched_get_priority_max(SCHED_FIFO);
  realtime_ = pthread_setschedparam(pthread_self(), SCHED_FIFO, &param) == 0;
  std::int64_t next = Now() + kPeriodNs;
  while (!stop_.load(std::memory_order_relaxed)) {
    const timespec at{static_cast<time_t>(next / 1'000'000'000),
                      static_cast<long>(next % 1'000'000'000)};
    clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &at, nullptr);
    const std::int64_t late = Now() - next;
    wakeups_.fetch_add(1, std::memory_order_relaxed);
    if (late > 10'000'000) late_10ms_.fetch_add(1, std::memory_order_relaxed);
    std::int64_t max = max_late_ns_.load(std::memory_order_relaxed);
    while (late > max && !max_late_ns_.compare_exchange_weak(max, late)) {
    }
    // After a long stall, the next wake-up is the next period from now: the missed ones are
    // one stall, not many late wake-ups.
    next += kPeriodNs;
    const std::int64_t now = Now();
    if (next < now) next = now + kPeriodNs;
  }
}

WakeupWindow WakeupProbe::TakeWindow() {
  WakeupWindow w;
  w.wakeups = wakeups_.exchange(0);
  w.late_10ms = late_10ms_.exchange(0);
  w.max_late_ms = static_cast<double>(max_late_ns_.exchange(0)) * 1e-6;
  return w;
}

}  // namespace etde::bench
