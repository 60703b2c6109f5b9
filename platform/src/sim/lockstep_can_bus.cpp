#include "footfollow/platform/sim/lockstep_can_bus.hpp"

#include <time.h>

#include "footfollow/core/contract.hpp"
#include "footfollow/hal/linux/linux_clock.hpp"

namespace ff::platform::sim {
namespace {
constexpr std::int64_t kWaitStep_ns = 1'000'000;  // a receive's wait in simulated time, per step
// Wall time: only for the bounded waits on the kernel, never for anything the run computes.
std::int64_t wallNs() { return hal::LinuxClock().now_ns(); }
void pauseUs(long us) {
  timespec ts{0, us * 1000};
  ::nanosleep(&ts, nullptr);
}
}  // namespace

Status LockstepCanBus::DeviceEnd::send(const hal::cia402::CanFrame& f) {
  auto s = inner_.send(f);
  if (s) ++written;
  return s;
}

Result<hal::cia402::CanRx> LockstepCanBus::DeviceEnd::receive(int timeout_ms) {
  auto r = inner_.receive(timeout_ms);
  if (r) ++read;
  return r;
}

bool LockstepCanBus::pastDeadline(std::int64_t deadline_wall_ns) noexcept {
  if (wallNs() <= deadline_wall_ns) return false;
  stalled_ = true;
  return true;
}

Status LockstepCanBus::send(const hal::cia402::CanFrame& f) {
  FF_EXPECTS(drives_ != nullptr, "LockstepCanBus: attach() the drives first");
  if (auto s = master_.send(f); !s) return s;
  ++to_frames_;
  to_bytes_ += f.dlc;
  return settle();
}

// Steps the drives until they have read every frame the master sent.
Status LockstepCanBus::settle() {
  const std::int64_t deadline = wallNs() + std::int64_t{wait_timeout_ms_} * 1'000'000;
  for (int polls = 0;; ++polls) {
    drives_->step();
    if (device_.read >= to_frames_) return {};
    if (polls == 0) ++kernel_waits_;
    if (pastDeadline(deadline)) return fail(Fault::kTimeout);
    if (polls > 2) pauseUs(20);
  }
}

Result<hal::cia402::CanRx> LockstepCanBus::receive(int timeout_ms) {
  FF_EXPECTS(drives_ != nullptr, "LockstepCanBus: attach() the drives first");
  drives_->step();
  if (pending() == 0 && timeout_ms > 0) waitForDrives(timeout_ms);
  if (pending() == 0) return fail(Fault::kTimeout);
  return take();
}

void LockstepCanBus::waitForDrives(int timeout_ms) {
  const std::int64_t t0 = clock_.now_ns();
  for (int k = 1; k <= timeout_ms && pending() == 0; ++k) {
    clock_.sleepUntil(t0 + k * kWaitStep_ns);
    drives_->step();
  }
}

// Reads one frame the drives have written (it is in the socket, or about to be).
Result<hal::cia402::CanRx> LockstepCanBus::take() {
  const std::int64_t deadline = wallNs() + std::int64_t{wait_timeout_ms_} * 1'000'000;
  for (int polls = 0;; ++polls) {
    auto rx = master_.receive(polls > 2 ? 1 : 0);
    if (rx) {
      ++from_frames_;
      from_bytes_ += rx->frame.dlc;
      rx->t_kernel_ns = 0;
      return rx;
    }
    if (rx.error() != Fault::kTimeout) return rx;
    if (polls == 0) ++kernel_waits_;
    if (pastDeadline(deadline)) return fail(Fault::kTimeout);
  }
}

}  // namespace ff::platform::sim
