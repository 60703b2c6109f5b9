#pragma once
// The lock-step CAN bus between the robot program's Cia402Link and the fake CiA 402 drives
// (hal::sim::Cia402DriveFake, stepped here, never on its own thread). A decorator around the
// master's end of the socketpair (FdCanTransport::socketPair()); the drives use deviceEnd(), which
// counts what they read and write. At each simulated instant:
//   - send() returns once the drives have handled the frame (they are stepped after every send);
//   - receive() steps the drives first, so the master reads every frame they have produced by now;
//   - receive(timeout_ms > 0) with nothing on the bus waits in simulated time: it moves the clock
//     on in 1 ms steps, stepping the drives at each, until a frame comes or timeout_ms has passed
//     (the master's poll() on a real bus wakes when a frame comes). The clock must advance on
//     sleepUntil() (hal::SimClock::Mode::kAutoAdvance): Cia402Link::open()/enableMotors() then
//     complete on one thread, deterministically. receive(0) never moves the clock.
// AF_UNIX SOCK_SEQPACKET delivers synchronously (the sender queues the record on the peer's
// receive queue before send() returns), so no call should ever wait for the kernel; kernelWaits()
// counts the times one did. Such a wait is bounded by wait_timeout_ms of wall time: past it the
// bus is stalled and the call fails with Fault::kTimeout (the run is void, never silently
// different). The master gets no kernel timestamps (t_kernel_ns = 0: wall time is not the run's).
// Thread: the simulator's one thread. No allocation.
#include <cstdint>

#include "footfollow/hal/cia402/can_frame.hpp"
#include "footfollow/hal/clock.hpp"
#include "footfollow/hal/sim/cia402_drive_fake.hpp"

namespace ff::platform::sim {

class LockstepCanBus final : public hal::cia402::CanTransport {
 public:
  // master: the master's end of the socketpair; device: the drives' end. The fake is attach()ed
  // after it is built on deviceEnd().
  LockstepCanBus(hal::cia402::CanTransport& master, hal::cia402::CanTransport& device, hal::Clock& clock,
                 int wait_timeout_ms = 2000) noexcept
      : master_(master), device_(device), clock_(clock), wait_timeout_ms_(wait_timeout_ms) {}
  [[nodiscard]] hal::cia402::CanTransport& deviceEnd() noexcept { return device_; }
  void attach(hal::sim::Cia402DriveFake& drives) noexcept { drives_ = &drives; }

  [[nodiscard]] Status send(const hal::cia402::CanFrame& f) override;
  [[nodiscard]] Result<hal::cia402::CanRx> receive(int timeout_ms) override;

  [[nodiscard]] bool stalled() const noexcept { return stalled_; }
  [[nodiscard]] std::uint64_t framesToDrives() const noexcept { return to_frames_; }
  [[nodiscard]] std::uint64_t framesFromDrives() const noexcept { return from_frames_; }
  [[nodiscard]] std::uint64_t bytesToDrives() const noexcept { return to_bytes_; }      // data bytes (DLC)
  [[nodiscard]] std::uint64_t bytesFromDrives() const noexcept { return from_bytes_; }  // data bytes (DLC)
  [[nodiscard]] std::uint64_t kernelWaits() const noexcept { return kernel_waits_; }

 private:
  // The drives' end, counted.
  class DeviceEnd final : public hal::cia402::CanTransport {
   public:
    explicit DeviceEnd(hal::cia402::CanTransport& inner) noexcept : inner_(inner) {}
    [[nodiscard]] Status send(const hal::cia402::CanFrame& f) override;
    [[nodiscard]] Result<hal::cia402::CanRx> receive(int timeout_ms) override;
    std::uint64_t read = 0, written = 0;

   private:
    hal::cia402::CanTransport& inner_;
  };
  [[nodiscard]] std::uint64_t pending() const noexcept { return device_.written - from_frames_; }
  [[nodiscard]] Status settle();
  void waitForDrives(int timeout_ms);
  [[nodiscard]] Result<hal::cia402::CanRx> take();
  [[nodiscard]] bool pastDeadline(std::int64_t deadline_wall_ns) noexcept;

  hal::cia402::CanTransport& master_;
  DeviceEnd device_;
  hal::Clock& clock_;
  int wait_timeout_ms_;
  hal::sim::Cia402DriveFake* drives_ = nullptr;
  std::uint64_t to_frames_ = 0, from_frames_ = 0, to_bytes_ = 0, from_bytes_ = 0;
  std::uint64_t kernel_waits_ = 0;
  bool stalled_ = false;
};

}  // namespace ff::platform::sim
