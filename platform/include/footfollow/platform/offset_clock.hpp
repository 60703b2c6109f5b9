#pragma once
// A clock that reads another clock minus an origin: time since the program started. The
// real-time program uses it over the real clock when it runs against the simulated world, whose
// time starts at 0 (the scenario's t = 0 is the program's start). Thread: any (the inner clock's
// guarantees). Deterministic: as the inner clock.
#include <cstdint>

#include "footfollow/hal/clock.hpp"

namespace ff::platform {

class OffsetClock final : public hal::Clock {
 public:
  OffsetClock(hal::Clock& inner, std::int64_t origin_ns) noexcept : inner_(inner), origin_ns_(origin_ns) {}
  [[nodiscard]] std::int64_t now_ns() const override { return inner_.now_ns() - origin_ns_; }
  void sleepUntil(std::int64_t t_ns) override { inner_.sleepUntil(t_ns + origin_ns_); }

 private:
  hal::Clock& inner_;
  std::int64_t origin_ns_;
};

}  // namespace ff::platform
