#include "footfollow/platform/sim/drives_odometry.hpp"

#include "footfollow/core/detmath.hpp"

namespace ff::platform::sim {
namespace {
// Counter delta across the int32 wrap (unsigned subtraction wraps correctly).
double delta(std::int32_t now, std::int32_t before) noexcept {
  return static_cast<double>(static_cast<std::int32_t>(static_cast<std::uint32_t>(now) - static_cast<std::uint32_t>(before)));
}
}  // namespace

void DrivesOdometry::update(std::int32_t left_counts, std::int32_t right_counts) noexcept {
  if (have_) {
    const double dl = hal::cia402::metresFromCounts(g_, (g_.invert_left ? -1.0 : 1.0) * delta(left_counts, left_));
    const double dr = hal::cia402::metresFromCounts(g_, (g_.invert_right ? -1.0 : 1.0) * delta(right_counts, right_));
    const double ds = 0.5 * (dl + dr), dth = (dr - dl) / g_.track_width_m;
    const double mid = pose_.theta_rad + 0.5 * dth;
    pose_.x_m += ds * detmath::cos(mid);
    pose_.y_m += ds * detmath::sin(mid);
    pose_.theta_rad += dth;
  }
  have_ = true;
  left_ = left_counts;
  right_ = right_counts;
}

}  // namespace ff::platform::sim
