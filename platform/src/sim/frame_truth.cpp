#include "footfollow/platform/sim/frame_truth.hpp"

#include "footfollow/core/detmath.hpp"

namespace ff::platform::sim {
namespace {
double dist(PointPx a, PointPx b) {
  const double dx = double{a.x_px} - b.x_px, dy = double{a.y_px} - b.y_px;
  return detmath::sqrt(dx * dx + dy * dy);
}

// Lowest-point errors of the two tracked feet against the two true ones.
void lowestPointErrors(const track::TrackOutput& to, const hal::world::RenderedFrame& f, FrameRecord& rec) noexcept {
  const PointPx t0 = f.feetPx[0].lowest_px, t1 = f.feetPx[1].lowest_px;
  const double straight = dist(to.foot[0].lowest, t0) + dist(to.foot[1].lowest, t1);
  const double crossed = dist(to.foot[0].lowest, t1) + dist(to.foot[1].lowest, t0);
  rec.lpPairError_px = 0.5 * (straight < crossed ? straight : crossed);
  const auto nearest = [&](PointPx p) {
    const double d0 = dist(p, t0), d1 = dist(p, t1);
    return d0 < d1 ? d0 : d1;
  };
  const double n0 = nearest(to.foot[0].lowest), n1 = nearest(to.foot[1].lowest);
  rec.lpError_px = n0 > n1 ? n0 : n1;
  const PointPx mid{0.5f * (t0.x_px + t1.x_px), 0.5f * (t0.y_px + t1.y_px)};
  rec.sError_px = dist(to.s, mid);
}
}  // namespace

FrameRecord frameRecord(const FrameTruthInputs& in, double target_distance_m) noexcept {
  FrameRecord rec{};
  const hal::world::RenderedFrame& f = in.frame;
  const follow::StepRecord& sr = in.out.record;
  rec.t_s = static_cast<double>(in.out.t_capture_ns) * 1e-9;
  rec.luxFeet = f.illuminance_lx;
  rec.luxRobot = in.light.steadyLux(in.robot.x_m, rec.t_s);
  rec.sensorLux = in.out.illuminance_lx;
  rec.state = sr.state;
  rec.motion = sr.motion;
  rec.stopReason = in.stopReason;
  rec.v_mps = in.out.cmd.v_mps;
  rec.w_radps = in.out.cmd.w_radps;
  rec.trueX_m = in.robot.x_m;
  rec.trueY_m = in.robot.y_m;
  rec.trueTh_rad = in.robot.theta_rad;
  const hal::world::PersonPose& pp = f.target;
  rec.personX_m = pp.body.pose.x_m;
  rec.personY_m = pp.body.pose.y_m;
  rec.personTh_rad = pp.body.pose.theta_rad;
  const double fx = 0.5 * (pp.feet[0].sole_m.x + pp.feet[1].sole_m.x);
  const double fy = 0.5 * (pp.feet[0].sole_m.y + pp.feet[1].sole_m.y);
  const double dx = fx - rec.trueX_m, dy = fy - rec.trueY_m;
  rec.distance_m = detmath::sqrt(dx * dx + dy * dy);
  rec.distanceError_m = rec.distance_m - target_distance_m;
  rec.feetDistanceEst_m = sr.feet_distance_m;
  rec.confidence = sr.confidence;
  rec.exposure_ms = f.exposure.exposure_ms;
  rec.gain = f.exposure.gain;
  rec.truthInView = f.feetPx[0].inView && f.feetPx[1].inView;
  const bool tracking = rec.state == follow::State::kFollow || rec.state == follow::State::kLost;
  rec.lpValid = tracking && sr.s_valid && in.tracker.foot[0].lowest_valid && in.tracker.foot[1].lowest_valid;
  if (rec.lpValid && rec.truthInView) lowestPointErrors(in.tracker, f, rec);
  return rec;
}

}  // namespace ff::platform::sim
