#include "footfollow/follow/firmware_step.hpp"

#include "footfollow/core/detmath.hpp"

namespace ff::follow {
namespace dm = ff::detmath;
namespace {

bool consistentBoxes(const RectPx& a, const RectPx& b, float max_shift_px) noexcept {
  const float ax = 0.5f * static_cast<float>(a.x0 + a.x1), ay = 0.5f * static_cast<float>(a.y0 + a.y1);
  const float bx = 0.5f * static_cast<float>(b.x0 + b.x1), by = 0.5f * static_cast<float>(b.y0 + b.y1);
  const float dx = ax - bx, dy = ay - by;
  if (dx * dx + dy * dy > max_shift_px * max_shift_px) return false;
  const float area_a = static_cast<float>(a.width()) * static_cast<float>(a.height());
  const float area_b = static_cast<float>(b.width()) * static_cast<float>(b.height());
  if (area_a <= 0.0f || area_b <= 0.0f) return false;
  return area_a < 1.5f * area_b && area_b < 1.5f * area_a;
}

}  // namespace

Status FirmwareStep::init(const FirmwareConfig& cfg) noexcept {
  loop_.reset();
  if (!dm::isFinite(cfg.consistent_shift_px) || cfg.consistent_shift_px <= 0.0f ||
      !dm::isFinite(cfg.reacquire_gate_px) || cfg.reacquire_gate_px <= 0.0f)
    return fail(Fault::kBadArgument);
  auto loop = FollowLoop::create(cfg.loop);
  if (!loop) return fail(loop.error());
  if (auto s = tracker_.init(cfg.tracker); !s) return s;
  cfg_ = cfg;
  loop_.emplace(*loop);
  plan_ = StepResult{};
  dt_ = StepDt{};
  have_box_ = have_seen_ = false;
  return {};
}

FirmwareOutput FirmwareStep::step(const ImageView& frame, std::int64_t t_ns, const BaseInputs& base,
                                  const OperatorInputs& op) noexcept {
  FirmwareOutput out;
  if (!loop_) {
    out.vision_fault = Fault::kBadArgument;
    return out;
  }
  // Once per step: the tracker (float) and the limiter (double) see the same time step.
  const double dt_s = dt_.next(t_ns);

  LoopInputs in;
  in.base = base;
  in.op = op;
  VisionInputs& v = in.vision;
  if (plan_.learn_background && !tracker_.backgroundReady()) {
    if (auto s = tracker_.addBackgroundFrame(frame); !s) out.vision_fault = s.error();
  } else if (plan_.run_acquisition && tracker_.backgroundReady()) {
    auto a = tracker_.acquire(frame);
    if (!a) {
      out.vision_fault = a.error();
      have_box_ = false;
    } else {
      out.acquire_status = a->region.status;
      if (a->region.status == track::AcquireStatus::kFound) {
        v.person_found = true;
        v.person_consistent = have_box_ && consistentBoxes(a->region.box, prev_box_, cfg_.consistent_shift_px);
        prev_box_ = a->region.box;
        have_box_ = true;
      } else {
        have_box_ = false;
      }
    }
  } else if (plan_.run_tracker && tracker_.learned()) {
    auto o = tracker_.step(frame, static_cast<float>(dt_s));
    if (!o) {
      out.vision_fault = o.error();
    } else {
      v.feature_valid = o->s_valid;
      v.confidence = o->confidence;
      in.s_px = o->s;
      if (have_seen_) {
        const float dx = o->s.x_px - last_seen_.x_px, dy = o->s.y_px - last_seen_.y_px;
        v.near_prediction = dx * dx + dy * dy <= cfg_.reacquire_gate_px * cfg_.reacquire_gate_px;
      }
    }
  }
  v.background_ready = tracker_.backgroundReady();

  LoopOutput lo = loop_->step(in, t_ns, dt_s);
  if (lo.machine.motion == Motion::kServo && lo.record.ibvs_fault == Fault::kNone) {
    last_seen_ = in.s_px;
    have_seen_ = true;
  }
  if (lo.machine.transitioned) {
    const Transition& tr = lo.machine.last;
    if (tr.to == State::kStandby) {
      tracker_.forget();
      have_box_ = false;
      have_seen_ = false;
      if (tr.from == State::kStopped) tracker_.resetBackground();
    }
  }
  plan_ = lo.machine;
  out.cmd = lo.cmd;
  out.machine = lo.machine;
  out.record = lo.record;
  return out;
}

}  // namespace ff::follow
