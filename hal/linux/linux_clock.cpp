#include "footfollow/hal/linux/linux_clock.hpp"

#include <cerrno>
#include <ctime>

namespace ff::hal {

std::int64_t monotonicNowNs() noexcept {
  timespec ts{};
  ::clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

std::int64_t LinuxClock::now_ns() const { return monotonicNowNs(); }

void LinuxClock::sleepUntil(std::int64_t t_ns) {
  if (t_ns <= 0) return;
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(t_ns / 1'000'000'000);
  ts.tv_nsec = static_cast<long>(t_ns % 1'000'000'000);
  // clock_nanosleep returns the error number (not -1/errno). EINTR: a signal arrived; the
  // absolute deadline is unchanged, so simply sleep again.
  while (::clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
  }
}

}  // namespace ff::hal
