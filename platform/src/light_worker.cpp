#include "footfollow/platform/light_worker.hpp"

#include <chrono>

#include "footfollow/platform/rt_thread.hpp"

namespace ff::platform {

void LightWorker::once() noexcept {
  auto r = sensor_.read();
  if (r) {
    status_.illuminance_lx.store(r->illuminance_lx, std::memory_order_relaxed);
    status_.t_last_ok_ns.store(clock_.now_ns(), std::memory_order_release);
    status_.failed.store(false, std::memory_order_release);
  } else {
    status_.errors.fetch_add(1, std::memory_order_relaxed);
    status_.failed.store(true, std::memory_order_release);
  }
}

void LightWorker::start() {
  quit_ = false;
  thread_ = std::thread([this] {
    nameCurrentThread("ff-light");
    std::int64_t next = clock_.now_ns();
    while (!quit_.load(std::memory_order_acquire)) {
      once();
      next += period_ns_;
      // Sleep in short real-time slices so stop() is prompt whatever the clock.
      while (!quit_.load(std::memory_order_acquire) && clock_.now_ns() < next)
        std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
  });
}

void LightWorker::stop() noexcept {
  quit_.store(true, std::memory_order_release);
  if (thread_.joinable()) thread_.join();
}

}  // namespace ff::platform
