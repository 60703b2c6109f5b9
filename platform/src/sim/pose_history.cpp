#include "footfollow/platform/sim/pose_history.hpp"

namespace ff::platform::sim {

void PoseHistory::sample(std::int64_t t_ns, const hal::world::Pose2& p) noexcept {
  if (n_ > 0 && ring_[head_].t_ns >= t_ns) {
    if (ring_[head_].t_ns == t_ns) ring_[head_].pose = p;
    return;
  }
  head_ = (head_ + 1) % kSamples;
  ring_[head_] = Sample{t_ns, p};
  if (n_ < kSamples) ++n_;
}

hal::world::Pose2 PoseHistory::robotPose(std::int64_t t_ns) const {
  if (n_ == 0) return {};
  if (t_ns >= at(0).t_ns) return at(0).pose;
  for (std::size_t age = 1; age < n_; ++age) {
    const Sample& a = at(age);
    if (a.t_ns > t_ns) continue;
    const Sample& b = at(age - 1);
    const double u = static_cast<double>(t_ns - a.t_ns) / static_cast<double>(b.t_ns - a.t_ns);
    return hal::world::Pose2{a.pose.x_m + u * (b.pose.x_m - a.pose.x_m), a.pose.y_m + u * (b.pose.y_m - a.pose.y_m),
                             a.pose.theta_rad + u * (b.pose.theta_rad - a.pose.theta_rad)};
  }
  return at(n_ - 1).pose;  // older than the history: the oldest known
}

}  // namespace ff::platform::sim
