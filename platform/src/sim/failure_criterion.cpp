#include "footfollow/platform/sim/failure_criterion.hpp"

namespace ff::platform::sim {

const char* failureReasonName(FailureReason r) noexcept {
  switch (r) {
    case FailureReason::kNone: return "none";
    case FailureReason::kTrackingError: return "tracking_error";
    case FailureReason::kDistance: return "distance";
    case FailureReason::kStopped: return "stopped";
    case FailureReason::kNeverAcquired: return "never_acquired";
  }
  return "?";
}

void FailureMonitor::declare(FailureReason why, double onset_s, double onsetLux) noexcept {
  r_.failed = true;
  r_.reason = why;
  r_.failT_s = onset_s;
  r_.failLux = onsetLux;
  // No good frame at all (it broke at once): the light at the onset is the best statement.
  r_.minLuxOk = minLuxBeforeBad_ < 1e8 ? minLuxBeforeBad_ : onsetLux;
}

bool FailureMonitor::update(const FailureSample& s) noexcept {
  if (r_.failed) return false;
  if (!everFollowed_) {
    if (s.following) {
      everFollowed_ = true;
      r_.firstFollow_s = s.t_s;
    } else {
      if (s.t_s > c_.acquireDeadline_s) {
        declare(FailureReason::kNeverAcquired, s.t_s, s.lux);
        return true;
      }
      return false;
    }
  }
  if (s.stopped) {
    declare(FailureReason::kStopped, s.t_s, s.lux);
    return true;
  }
  if (s.distance_m > c_.maxDistance_m) {
    declare(FailureReason::kDistance, inBad_ ? badSince_s_ : s.t_s, inBad_ ? badSinceLux_ : s.lux);
    return true;
  }
  // Feet outside the image cannot be judged here (the distance rule above still applies). Such a
  // frame is neutral: it neither ends a bad stretch nor counts as following at its light.
  if (!s.truthInView) return false;
  const bool bad = !s.errorValid || !(s.error_px <= c_.maxError_px);
  if (bad) {
    if (!inBad_) {
      inBad_ = true;
      badSince_s_ = s.t_s;
      badSinceLux_ = s.lux;
    }
    if (s.t_s - badSince_s_ > c_.maxBad_s) {
      declare(FailureReason::kTrackingError, badSince_s_, badSinceLux_);
      return true;
    }
    return false;
  }
  inBad_ = false;
  if (s.lux < minLuxBeforeBad_) minLuxBeforeBad_ = s.lux;
  r_.minLuxOk = minLuxBeforeBad_;
  return false;
}

}  // namespace ff::platform::sim
