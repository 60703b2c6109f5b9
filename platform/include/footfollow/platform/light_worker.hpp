#pragma once
// The light thread: reads the (possibly blocking, sysfs) light sensor every period and publishes
// the result in a LightStatus. A failed read sets `failed`; a good one clears it and stamps
// t_last_ok_ns. Normal priority, thread name "ff-light". Thread: start/stop from the owner.
#include <atomic>
#include <thread>

#include "footfollow/hal/clock.hpp"
#include "footfollow/hal/light_sensor.hpp"
#include "footfollow/platform/light_status.hpp"

namespace ff::platform {

class LightWorker {
 public:
  LightWorker(hal::Clock& clock, hal::LightSensor& sensor, LightStatus& status, std::int64_t period_ns) noexcept
      : clock_(clock), sensor_(sensor), status_(status), period_ns_(period_ns) {}
  LightWorker(const LightWorker&) = delete;
  LightWorker& operator=(const LightWorker&) = delete;
  ~LightWorker() { stop(); }

  void once() noexcept;
  void start();
  void stop() noexcept;

 private:
  hal::Clock& clock_;
  hal::LightSensor& sensor_;
  LightStatus& status_;
  std::int64_t period_ns_;
  std::atomic<bool> quit_{false};
  std::thread thread_;
};

}  // namespace ff::platform
