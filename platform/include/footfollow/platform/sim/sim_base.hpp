#pragma once
// The simulated base under the program's motor link, in lock-step with the simulator's clock:
//   - ARCOS (every motor.transport but "can"): the fake Pioneer on a pty, the program's ArcosLink
//     over SerialPort through LockstepTransport (lockstep_transport.hpp); the true pose is the
//     fake's ground truth;
//   - CAN (motor.transport = "can"): two fake CiA 402 drives on a socketpair, the program's
//     Cia402Link through LockstepCanBus (lockstep_can_bus.hpp); the drives have no pose, so the
//     true pose is the dead reckoning of their position counters (drives_odometry.hpp).
// The simulator services the base at every event and samples the pose it returns.
// Thread: the simulator's one thread. Allocation: makeSimBase() only.
#include <cstdint>
#include <memory>
#include <string>

#include "footfollow/core/result.hpp"
#include "footfollow/hal/motor_link.hpp"
#include "footfollow/hal/sim/cia402_drive_fake.hpp"
#include "footfollow/hal/sim/fake_pioneer.hpp"
#include "footfollow/hal/sim/sim_clock.hpp"
#include "footfollow/hal/sim/world/geometry.hpp"
#include "footfollow/platform/config.hpp"
#include "footfollow/platform/sim/sim_devices.hpp"

namespace ff::platform::sim {

// What went over the link. ARCOS: packets to the base and bytes each way; CAN: frames to the
// drives and data bytes (DLC) each way.
struct WireCounts {
  std::uint64_t frames_to_robot = 0, bytes_to_robot = 0, bytes_from_robot = 0;
};

class SimBase {
 public:
  virtual ~SimBase();
  // The program's link opens (ARCOS handshake; CAN: NMT, SDO, first heartbeats), in simulated time.
  [[nodiscard]] virtual Status openLink(std::string* why) = 0;
  // Moves the base to t_ns (the clock's now) and returns its true pose there.
  [[nodiscard]] virtual hal::world::Pose2 service(std::int64_t t_ns) = 0;
  [[nodiscard]] virtual hal::MotorLink& link() noexcept = 0;
  [[nodiscard]] virtual bool stalled() const noexcept = 0;  // the lock-step channel timed out: run void
  [[nodiscard]] virtual WireCounts wire() const noexcept = 0;
  virtual void closeLink() = 0;
  [[nodiscard]] virtual hal::sim::FakePioneer* pioneer() noexcept { return nullptr; }     // ARCOS only
  [[nodiscard]] virtual hal::sim::Cia402DriveFake* drives() noexcept { return nullptr; }  // CAN only
};

// The base the plan asks for (plan.can_bus), on the simulator's clock. *why names a failure.
[[nodiscard]] Result<std::unique_ptr<SimBase>> makeSimBase(const SimDevicePlan& plan, const Config& c, hal::SimClock& clock,
                                                           std::string* why);
[[nodiscard]] Result<std::unique_ptr<SimBase>> makeArcosSimBase(const SimDevicePlan& plan, const Config& c,
                                                                hal::SimClock& clock, std::string* why);
[[nodiscard]] Result<std::unique_ptr<SimBase>> makeCanSimBase(const SimDevicePlan& plan, hal::SimClock& clock,
                                                              std::string* why);

}  // namespace ff::platform::sim
