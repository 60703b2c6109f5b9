#pragma once
// The program's devices, built once from the configuration (static wiring, ArduPilot style):
//   camera.backend   v4l2 (V4l2Camera) | sim (the simulated world's camera)
//   motor.transport  serial | tcp (ArcosLink) | can (Cia402Link on can.interface) |
//                    sim (ArcosLink over a pty to the fake Pioneer); with sim.enabled, "can"
//                    talks to fake CiA 402 drives over a socketpair
//   light.backend    iio (IioLightSensor) | sim (the world's light meter) | none
// With any simulated device the program's clock is time since start (the world's t = 0). The
// simulated camera and light sensor sit on the simulated base; with a real base they see the
// world from its start pose (a robot on a bench).
// build() only constructs (and starts the fakes' threads); the program opens the devices.
// Thread: the main thread. Allocation: build() only.
#include <memory>
#include <optional>
#include <string>

#include "footfollow/hal/camera.hpp"
#include "footfollow/hal/light_sensor.hpp"
#include "footfollow/hal/linux/arcos_link.hpp"
#include "footfollow/hal/linux/cia402_link.hpp"
#include "footfollow/hal/linux/linux_clock.hpp"
#include "footfollow/hal/linux/socketcan_transport.hpp"
#include "footfollow/hal/motor_link.hpp"
#include "footfollow/hal/sim/cia402_drive_fake.hpp"
#include "footfollow/hal/sim/fake_pioneer.hpp"
#include "footfollow/platform/config.hpp"
#include "footfollow/platform/offset_clock.hpp"
#include "footfollow/platform/sim/world_devices.hpp"

namespace ff::program {

class Devices {
 public:
  Devices() = default;
  Devices(const Devices&) = delete;
  Devices& operator=(const Devices&) = delete;
  ~Devices();

  // false with *why naming the key or device when the configuration cannot be wired.
  [[nodiscard]] bool build(const platform::Config& c, std::string* why);

  [[nodiscard]] hal::Clock& clock() noexcept { return offset_ ? static_cast<hal::Clock&>(*offset_) : real_; }
  [[nodiscard]] hal::MotorLink& link() noexcept { return *link_; }
  [[nodiscard]] hal::ArcosLink* arcos() noexcept { return arcos_.get(); }
  [[nodiscard]] hal::Camera& camera() noexcept { return *camera_; }
  [[nodiscard]] hal::LightSensor* light() noexcept { return light_; }
  [[nodiscard]] bool simulated() const noexcept { return offset_.has_value(); }

 private:
  [[nodiscard]] bool buildLink(const platform::Config& c, std::string* why);
  [[nodiscard]] bool buildCamera(const platform::Config& c, std::string* why);
  [[nodiscard]] bool buildLight(const platform::Config& c, std::string* why);

  hal::LinuxClock real_;
  std::optional<platform::OffsetClock> offset_;
  // motor link
  std::unique_ptr<hal::sim::FakePioneer> fake_pioneer_;
  std::unique_ptr<hal::ArcosTransport> arcos_transport_;
  std::unique_ptr<hal::ArcosLink> arcos_;
  std::optional<hal::FdCanTransport> can_bus_, can_fake_bus_;
  std::unique_ptr<hal::sim::Cia402DriveFake> fake_drives_;
  std::unique_ptr<hal::Cia402Link> cia402_;
  hal::MotorLink* link_ = nullptr;
  // the simulated world (camera and light) and where the simulated base is
  std::unique_ptr<hal::world::PoseSource> pose_;
  std::unique_ptr<platform::sim::WorldDevices> world_;
  std::unique_ptr<hal::Camera> v4l2_;
  hal::Camera* camera_ = nullptr;
  std::unique_ptr<hal::LightSensor> iio_;
  hal::LightSensor* light_ = nullptr;
};

}  // namespace ff::program
