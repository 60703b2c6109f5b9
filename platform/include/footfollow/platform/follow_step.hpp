#pragma once
// VisionStep adapter around the pure firmware (ff::follow::FirmwareStep). Maps the firmware's
// state to the platform's FollowMode: STANDBY/ACQUIRE and the power-on STOPPED -> kIdle (zero),
// FOLLOW -> kFollow, LOST -> kLost, a fault STOPPED -> kStopped with a Fault. The adapter arms the
// firmware at start, once the camera has delivered settle_frames frames (its auto exposure has
// settled, so the background is not learned from frames that are still brightening), leaving
// power-on STOPPED; retried, as a rising edge, until accepted, e.g. once the link is up; rearm()
// arms it again. The firmware's time input is the frame's capture
// time. Link freshness: the base counts as connected only while its status-packet count advanced
// within link_fresh_ns of this step (the supervisor's status timeout: config_derive.hpp).
// Thread: the frame thread. No allocation after init().
#include <cstdint>

#include "footfollow/follow/firmware_step.hpp"
#include "footfollow/platform/vision_step.hpp"

namespace ff::platform {

class FollowStep final : public VisionStep {
 public:
  [[nodiscard]] Status init(const follow::FirmwareConfig& cfg, std::int64_t link_fresh_ns, int settle_frames = 0) noexcept;
  FirmwareOutput step(const StepInputs& in) noexcept override;
  void rearm() noexcept override { arm_wanted_ = true; }
  // Frame thread (or after it stopped): the firmware, its state and the last vision fault.
  [[nodiscard]] const follow::FirmwareStep& firmware() const noexcept { return fw_; }
  [[nodiscard]] follow::State state() const noexcept { return fw_.state(); }
  [[nodiscard]] Fault lastVisionFault() const noexcept { return last_vision_fault_; }
  [[nodiscard]] std::uint32_t steps(follow::State s) const noexcept { return per_state_[static_cast<int>(s)]; }

 private:
  [[nodiscard]] follow::BaseInputs baseInputs(const StepInputs& in) noexcept;
  follow::FirmwareStep fw_;
  std::int64_t link_fresh_ns_ = 300'000'000;
  int settle_frames_ = 0;   // frames still to pass before the first arm
  bool arm_wanted_ = true;  // arm at start, and after rearm(), until the firmware leaves STOPPED
  bool arm_level_ = false;  // the firmware acts on a rising edge: pulse it
  Fault last_vision_fault_ = Fault::kNone;
  std::uint32_t per_state_[5] = {};
  std::uint32_t last_packets_ = 0;
  std::int64_t last_packet_ns_ = 0;
};

}  // namespace ff::platform
