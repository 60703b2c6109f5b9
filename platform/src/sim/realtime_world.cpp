#include "footfollow/platform/sim/realtime_world.hpp"

#include "footfollow/core/detmath.hpp"
#include "footfollow/platform/sim/sim_devices.hpp"

namespace ff::platform::sim {

hal::world::Pose2 FakePioneerPose::robotPose(std::int64_t) const {
  const hal::sim::FakeGroundTruth t = fake_.truth();
  return hal::world::Pose2{t.x_m, t.y_m, t.theta_rad};
}

hal::world::Pose2 DrivesPose::robotPose(std::int64_t) const {
  const std::int32_t l = drives_.status(0).position_counts, r = drives_.status(1).position_counts;
  std::lock_guard lock(mu_);
  if (have_) {
    const double dl = hal::cia402::metresFromCounts(g_, (g_.invert_left ? -1.0 : 1.0) * static_cast<double>(l - left_));
    const double dr = hal::cia402::metresFromCounts(g_, (g_.invert_right ? -1.0 : 1.0) * static_cast<double>(r - right_));
    const double ds = 0.5 * (dl + dr), dth = (dr - dl) / g_.track_width_m;
    const double mid = pose_.theta_rad + 0.5 * dth;
    pose_.x_m += ds * detmath::cos(mid);
    pose_.y_m += ds * detmath::sin(mid);
    pose_.theta_rad += dth;
  }
  have_ = true;
  left_ = l;
  right_ = r;
  return pose_;
}

Result<std::unique_ptr<RealtimeWorld>> RealtimeWorld::create(const Config& c, hal::Clock& clock,
                                                             const hal::world::PoseSource& pose, std::string* why) {
  auto plan = planSimDevices(c, why);
  if (!plan) return fail(plan.error());
  std::unique_ptr<RealtimeWorld> w(new RealtimeWorld());
  const auto bad = [&](const char* m) -> Result<std::unique_ptr<RealtimeWorld>> {
    if (why != nullptr) *why = m;
    return fail(Fault::kBadArgument);
  };
  const char* m = nullptr;
  auto wr = hal::world::World::create(scenarioWorld(plan->scenario), &m);
  if (!wr) return bad(m ? m : "sim: bad world");
  w->world_.emplace(*wr);
  auto r = hal::world::WorldRenderer::create(*w->world_, plan->render, &m);
  if (!r) return bad(m ? m : "sim: bad camera");
  w->renderer_ = std::move(*r);
  w->camera_ = std::make_unique<hal::sim::WorldCamera>(*w->renderer_, pose, clock, plan->camera);
  auto lm = hal::world::LightSensorModel::create(plan->light, &m);
  if (!lm) return bad(m ? m : "sim: bad light sensor");
  w->light_.emplace(w->world_->illumination(), clock, pose, *lm);
  return w;
}

}  // namespace ff::platform::sim
