#include "footfollow/platform/sim/world_devices.hpp"

#include "footfollow/platform/sim/sim_devices.hpp"

namespace ff::platform::sim {

hal::world::Pose2 FakePioneerPose::robotPose(std::int64_t) const {
  const hal::sim::FakeGroundTruth t = fake_.truth();
  return hal::world::Pose2{t.x_m, t.y_m, t.theta_rad};
}

hal::world::Pose2 DrivesPose::robotPose(std::int64_t) const {
  const std::int32_t l = drives_.status(0).position_counts, r = drives_.status(1).position_counts;
  std::lock_guard lock(mu_);
  odo_.update(l, r);
  return odo_.pose();
}

Result<std::unique_ptr<WorldDevices>> WorldDevices::create(const Config& c, hal::Clock& clock,
                                                             const hal::world::PoseSource& pose, std::string* why) {
  auto plan = planSimDevices(c, why);
  if (!plan) return fail(plan.error());
  return create(*plan, clock, pose, why);
}

Result<std::unique_ptr<WorldDevices>> WorldDevices::create(const SimDevicePlan& plan, hal::Clock& clock,
                                                             const hal::world::PoseSource& pose, std::string* why) {
  std::unique_ptr<WorldDevices> w(new WorldDevices());
  const auto bad = [&](const char* m) -> Result<std::unique_ptr<WorldDevices>> {
    if (why != nullptr) *why = m;
    return fail(Fault::kBadArgument);
  };
  const char* m = nullptr;
  auto wr = hal::world::World::create(scenarioWorld(plan.scenario), &m);
  if (!wr) return bad(m ? m : "sim: bad world");
  w->world_.emplace(*wr);
  auto r = hal::world::WorldRenderer::create(*w->world_, plan.render, &m);
  if (!r) return bad(m ? m : "sim: bad camera");
  w->renderer_ = std::move(*r);
  w->camera_ = std::make_unique<hal::sim::WorldCamera>(*w->renderer_, pose, clock, plan.camera);
  auto lm = hal::world::LightSensorModel::create(plan.light, &m);
  if (!lm) return bad(m ? m : "sim: bad light sensor");
  w->light_.emplace(w->world_->illumination(), clock, pose, *lm);
  return w;
}

}  // namespace ff::platform::sim
