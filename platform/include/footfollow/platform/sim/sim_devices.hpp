#pragma once
// What a simulated run builds from the robot's configuration, in one place: the world (the
// scenario of [sim]), the simulated devices (world camera with its own camera rig taken from
// [camera]/[mount], the world light sensor, the base: the fake Pioneer with the P3-DX's SIP cycle
// and top speed, or with motor.transport = "can" two fake CiA 402 drives on [can]'s node ids),
// and the program itself exactly as `footfollow` derives it (config_derive.hpp): firmware,
// supervisor, link. Every noise seed derives from sim.seed (the firmware's tracker seed too), so a
// trial is a function of the configuration and that seed.
// Thread: any. Allocation: strings of the error message only.
#include <cstdint>
#include <string>

#include "footfollow/core/result.hpp"
#include "footfollow/hal/linux/arcos_link.hpp"
#include "footfollow/hal/linux/cia402_link.hpp"
#include "footfollow/hal/sim/cia402_drive_fake.hpp"
#include "footfollow/hal/sim/fake_pioneer_robot.hpp"
#include "footfollow/hal/sim/world/renderer.hpp"
#include "footfollow/hal/sim/world/world_light_sensor.hpp"
#include "footfollow/hal/sim/world_camera.hpp"
#include "footfollow/platform/config.hpp"
#include "footfollow/platform/follow_stack.hpp"
#include "footfollow/platform/sim/scenario.hpp"

namespace ff::platform::sim {

struct SimDevicePlan {
  ScenarioConfig scenario{};
  hal::world::RenderConfig render{};
  hal::sim::WorldCameraConfig camera{};
  hal::world::LightSensorConfig light{};
  hal::sim::FakePioneerConfig fake{};
  hal::ArcosLinkConfig link{};
  bool can_bus = false;             // motor.transport = "can": CiA 402 drives on a socketpair, else the fake Pioneer
  hal::Cia402LinkConfig can_link{};                // the program's CiA 402 master (cia402LinkConfig)
  hal::sim::Cia402DriveFakeConfig drives{};        // the fake drives: can.left_node, can.right_node
  StackConfig stack{};
  std::int64_t start_ns = 0;        // world time at which the program starts
  double end_s = 0.0;               // world time at which the run ends
  double target_distance_m = 1.3;   // the servo target: axle to the feet with s at s*
};

// Seed of one noise stream of a trial (splitmix64 of the trial seed and a salt).
[[nodiscard]] std::uint64_t trialSeed(std::uint64_t seed, std::uint64_t salt) noexcept;
// kBadArgument with *why naming the key for a configuration the simulation cannot run.
[[nodiscard]] Result<SimDevicePlan> planSimDevices(const Config& c, std::string* why);

}  // namespace ff::platform::sim
