#pragma once
// LinuxClock: CLOCK_MONOTONIC, sleeping with clock_nanosleep(TIMER_ABSTIME) so a periodic loop
// keeps an absolute schedule (no drift from wake-up latency). Times in ns since boot.
// The one place in hal/ that reads the real clock. Thread: any (stateless). Not deterministic.
#include <cstdint>

#include "footfollow/hal/clock.hpp"

namespace ff::hal {

// CLOCK_MONOTONIC in ns; for OS timeouts on real fds (never for logic that a SimClock may drive).
[[nodiscard]] std::int64_t monotonicNowNs() noexcept;

class LinuxClock final : public Clock {
 public:
  [[nodiscard]] std::int64_t now_ns() const override;
  // Retries on EINTR until t_ns is reached. Never allocates.
  void sleepUntil(std::int64_t t_ns) override;
};

}  // namespace ff::hal
