#pragma once
// When does following fail? Pure, fed once per simulated frame:
//   - tracking error: the lowest-point error against the true feet (the worst of the two tracked
//     lowest points' distance to the nearest true one, px) exceeds maxError_px (X) continuously for
//     longer than maxBad_s (Y); a frame where the feet are in view but the tracker gives no lowest
//     points counts as bad; a frame with a foot outside the image is neutral (not judged);
//   - distance: the true axle-to-feet distance exceeds maxDistance_m (Z) (the person got away);
//   - the robot stopped (STOPPED after having followed: a latched fault);
//   - never acquired: not in FOLLOW by acquireDeadline_s.
// Before the first FOLLOW only the acquisition deadline applies. The failure time is the ONSET of
// the bad streak (the last moment following still worked); the illuminance recorded is the feet's
// at that moment. The minimum illuminance "at which following still worked" is the lowest feet
// illuminance over the frames before the onset; a trial that never fails is censored at the
// lowest illuminance it reached. Defaults and reasons: docs/results.md.
// Thread: one owner. Deterministic: yes. No allocation.
#include <cstdint>

namespace ff::platform::sim {

struct FailureCriterionConfig {
  double maxError_px = 50.0;      // X: about one shoe length in the image at the following distance
  double maxBad_s = 1.0;          // Y: twice the firmware's LOST timeout (0.5 s)
  double maxDistance_m = 5.0;     // Z: a shoe is ~10 px wide there; docs/results.md (Failure criterion)
  double acquireDeadline_s = 12.0;
};

enum class FailureReason : std::uint8_t { kNone = 0, kTrackingError, kDistance, kStopped, kNeverAcquired };
[[nodiscard]] const char* failureReasonName(FailureReason r) noexcept;

struct FailureSample {
  double t_s = 0.0;
  double lux = 0.0;            // illuminance at the feet (steady, lx)
  bool following = false;      // the machine is in FOLLOW or LOST this frame
  bool stopped = false;        // the machine is STOPPED this frame
  bool truthInView = false;    // both true lowest points are inside the image
  bool errorValid = false;     // the tracker gave both lowest points this frame
  double error_px = 0.0;       // mean lowest-point error (valid if errorValid)
  double distance_m = 0.0;     // true axle-to-feet distance
};

struct FailureResult {
  bool failed = false;
  FailureReason reason = FailureReason::kNone;
  double failT_s = -1.0;        // onset (see above); -1 if not failed
  double failLux = -1.0;        // feet illuminance at the onset
  double minLuxOk = 1e9;        // lowest feet illuminance while following still worked
  double firstFollow_s = -1.0;  // first frame in FOLLOW/LOST
};

class FailureMonitor {
 public:
  explicit FailureMonitor(const FailureCriterionConfig& c = {}) noexcept : c_(c) {}
  // Returns true on the frame the failure is declared (once); later samples are ignored.
  bool update(const FailureSample& s) noexcept;
  [[nodiscard]] const FailureResult& result() const noexcept { return r_; }
  [[nodiscard]] const FailureCriterionConfig& config() const noexcept { return c_; }
  [[nodiscard]] bool badNow() const noexcept { return inBad_; }

 private:
  void declare(FailureReason why, double onset_s, double onsetLux) noexcept;
  FailureCriterionConfig c_;
  FailureResult r_{};
  bool everFollowed_ = false;
  bool inBad_ = false;
  double badSince_s_ = 0.0, badSinceLux_ = 0.0;
  double minLuxBeforeBad_ = 1e9;  // min lux of the good frames (the streak's frames excluded)
};

}  // namespace ff::platform::sim
