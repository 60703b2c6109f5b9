#pragma once
// Where the simulated robot truly is, for the simulated devices mounted on it (the world camera
// renders from it, the world light sensor reads the light there). The simulator samples the
// base's true pose (the fake Pioneer's ground truth, or the fake drives' dead reckoning) after
// each time it services it; robotPose(t) interpolates between the two samples around t (exact at
// a sample). The simulator samples at every capture time, so a frame is rendered from the exact
// pose of its exposure start.
// Thread: the simulator's one thread. Deterministic: yes. No allocation.
#include <array>
#include <cstddef>
#include <cstdint>

#include "footfollow/hal/sim/fake_pioneer_robot.hpp"
#include "footfollow/hal/sim/world/world_light_sensor.hpp"

namespace ff::platform::sim {

class PoseHistory final : public hal::world::PoseSource {
 public:
  // Samples must come in non-decreasing time; a sample at the newest sample's time replaces it.
  void sample(std::int64_t t_ns, const hal::world::Pose2& pose) noexcept;
  void sample(std::int64_t t_ns, const hal::sim::FakeGroundTruth& truth) noexcept {
    sample(t_ns, hal::world::Pose2{truth.x_m, truth.y_m, truth.theta_rad});
  }
  [[nodiscard]] hal::world::Pose2 robotPose(std::int64_t t_ns) const override;
  [[nodiscard]] bool empty() const noexcept { return n_ == 0; }

 private:
  struct Sample {
    std::int64_t t_ns = 0;
    hal::world::Pose2 pose{};
  };
  static constexpr std::size_t kSamples = 64;  // > samples per frame period (ticks, frames, light)
  [[nodiscard]] const Sample& at(std::size_t age) const noexcept { return ring_[(head_ + kSamples - age) % kSamples]; }
  std::array<Sample, kSamples> ring_{};
  std::size_t head_ = 0;  // newest
  std::size_t n_ = 0;
};

}  // namespace ff::platform::sim
