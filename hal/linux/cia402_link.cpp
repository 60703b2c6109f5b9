// CiA 402 velocity-mode master for the two wheel drives. Protocol: docs/protocols/cia402.md.
#include "footfollow/hal/linux/cia402_link.hpp"

#include "footfollow/core/detmath.hpp"
#include "footfollow/hal/cia402/cia402_frames.hpp"

namespace ff::hal {

using namespace cia402;

namespace {
constexpr std::int64_t kMsToNs = 1000000;
constexpr int kPollSliceMs = 5;
}  // namespace

Status Cia402Link::open() {
  if (!validNode(cfg_.left_node) || !validNode(cfg_.right_node) || cfg_.left_node == cfg_.right_node ||
      !validGeometry(cfg_.geometry) || cfg_.heartbeat_timeout_ms <= 0 || cfg_.open_timeout_ms <= 0)
    return fail(Fault::kBadArgument);
  for (auto& d : drive_) d = Cia402DriveStatus{};
  state_ = MotorState{};
  odom_init_ = false;
  tripped_ = false;
  want_enabled_ = false;
  last_cw_[0] = last_cw_[1] = 0;
  // Everything to pre-operational so SDO works and PDOs are off while configuring.
  if (auto s = bus_.send(encodeNmt(NmtCommand::kPreOperational, 0)); !s) return s;
  const std::uint8_t nodes[2] = {cfg_.left_node, cfg_.right_node};
  for (std::uint8_t n : nodes) {
    if (auto s = sdoWrite(n, kObjModesOfOperation, 0, static_cast<std::uint32_t>(kModeProfileVelocity), 1); !s) return s;
  }
  for (std::uint8_t n : nodes) {
    if (auto s = bus_.send(encodeNmt(NmtCommand::kStart, n)); !s) return s;
  }
  // Wait for an Operational heartbeat and a first TPDO1 from both drives (SYNC elicits TPDOs).
  const std::int64_t deadline = clock_.now_ns() + cfg_.open_timeout_ms * kMsToNs;
  open_ = true;
  for (;;) {
    if (auto s = sendBoth(kCwDisableVoltage, kCwDisableVoltage, 0, 0); !s) {
      open_ = false;
      return s;
    }
    const std::int64_t slice_end = clock_.now_ns() + 20 * kMsToNs;
    while (clock_.now_ns() < slice_end) {
      auto rx = bus_.receive(kPollSliceMs);
      if (rx) handle(*rx, clock_.now_ns());
      else if (rx.error() == Fault::kIo) {
        open_ = false;
        return fail(Fault::kIo);
      }
    }
    bool ready = true;
    for (const auto& d : drive_)
      ready = ready && d.nmt == NmtState::kOperational && d.tpdo1_count > 0 && !d.heartbeat_lost;
    if (ready) return {};
    if (clock_.now_ns() > deadline) {
      open_ = false;
      return fail(Fault::kTimeout);
    }
  }
}

Status Cia402Link::sdoWrite(std::uint8_t node, std::uint16_t index, std::uint8_t sub, std::uint32_t v, int size) {
  sdo_pending_ = true;
  sdo_node_ = node;
  sdo_result_ = 0;
  if (auto s = bus_.send(encodeSdoDownload(node, index, sub, v, size)); !s) return s;
  const std::int64_t deadline = clock_.now_ns() + cfg_.sdo_timeout_ms * kMsToNs;
  while (sdo_result_ == 0 && clock_.now_ns() < deadline) {
    auto rx = bus_.receive(kPollSliceMs);
    if (rx) handle(*rx, clock_.now_ns());
    else if (rx.error() == Fault::kIo) return fail(Fault::kIo);
  }
  sdo_pending_ = false;
  if (sdo_result_ == 0) return fail(Fault::kTimeout);
  if (sdo_result_ < 0) return fail(Fault::kProtocol);
  return {};
}

void Cia402Link::handle(const CanRx& rx, std::int64_t now_ns) {
  const Classified c = classify(rx.frame);
  int side = -1;
  if (c.node == cfg_.left_node) side = 0;
  else if (c.node == cfg_.right_node) side = 1;
  if (side < 0) return;  // other nodes on the bus (or NMT/SYNC from another master)
  Cia402DriveStatus& d = drive_[side];
  switch (c.kind) {
    case FrameKind::kHeartbeat: {
      auto hb = decodeHeartbeat(rx.frame);
      if (!hb) { ++state_.checksum_errors; return; }
      // A boot-up after Operational means the drive rebooted: it lost its state, treat as lost.
      if (*hb == NmtState::kBootUp && d.nmt == NmtState::kOperational) d.heartbeat_lost = true;
      d.nmt = *hb;
      d.t_heartbeat_ns = now_ns;
      return;
    }
    case FrameKind::kTpdo1: {
      auto p = decodeTpdo1(rx.frame);
      if (!p) { ++state_.checksum_errors; return; }
      d.statusword = p->statusword;
      d.state = decodeStatusword(p->statusword);
      d.velocity_cps = p->velocity_actual;
      ++d.tpdo1_count;
      ++state_.packets;
      state_.t_rx_ns = now_ns;
      return;
    }
    case FrameKind::kTpdo2: {
      auto p = decodeTpdo2(rx.frame);
      if (!p) { ++state_.checksum_errors; return; }
      d.position_counts = p->position_actual;
      d.dc_link_mV = p->dc_link_mV;
      pos_new_[side] = true;
      ++d.tpdo2_count;
      return;
    }
    case FrameKind::kEmcy: {
      auto e = decodeEmcy(rx.frame);
      if (!e) { ++state_.checksum_errors; return; }
      d.last_emcy_code = e->error_code;
      if (e->error_code != 0) tripped_ = true;  // error code 0 = "error reset / no error"
      return;
    }
    case FrameKind::kSdoReply: {
      auto r = decodeSdoReply(rx.frame);
      if (!r) { ++state_.checksum_errors; return; }
      if (sdo_pending_ && c.node == sdo_node_) sdo_result_ = r->ok ? 1 : -1;
      return;
    }
    default:
      return;
  }
}

void Cia402Link::drain() {
  for (int i = 0; i < 64; ++i) {  // bounded: at most 64 frames per call
    auto rx = bus_.receive(0);
    if (!rx) break;
    handle(*rx, clock_.now_ns());
  }
}

void Cia402Link::checkHeartbeats(std::int64_t now_ns) {
  for (auto& d : drive_) {
    if (d.t_heartbeat_ns != 0 && now_ns - d.t_heartbeat_ns > cfg_.heartbeat_timeout_ms * kMsToNs) d.heartbeat_lost = true;
    if (d.heartbeat_lost || d.state == DriveState::kFault || d.state == DriveState::kFaultReactionActive) tripped_ = true;
  }
}

bool Cia402Link::healthy() const noexcept {
  if (!open_ || tripped_) return false;
  for (const auto& d : drive_)
    if (d.heartbeat_lost) return false;
  return true;
}

void Cia402Link::tripToQuickStop() {
  want_enabled_ = false;
  (void)sendBoth(kCwQuickStop, kCwQuickStop, 0, 0);
}

Status Cia402Link::sendBoth(std::uint16_t cw_left, std::uint16_t cw_right, std::int32_t vl, std::int32_t vr) {
  if (!open_) return fail(Fault::kIo);
  last_cw_[0] = cw_left;
  last_cw_[1] = cw_right;
  auto a = bus_.send(encodeRpdo1(cfg_.left_node, cw_left, vl));
  auto b = bus_.send(encodeRpdo1(cfg_.right_node, cw_right, vr));
  auto c = bus_.send(encodeSync());
  if (c) ++syncs_;
  t_last_sync_ns_ = clock_.now_ns();
  if (!a) return a;
  if (!b) return b;
  return c;
}

Status Cia402Link::enableMotors(bool on) {
  if (!open_) return fail(Fault::kLinkLost);
  if (!on) {
    want_enabled_ = false;
    return sendBoth(kCwDisableVoltage, kCwDisableVoltage, 0, 0);
  }
  drain();
  const std::int64_t now = clock_.now_ns();
  const std::uint8_t nodes[2] = {cfg_.left_node, cfg_.right_node};
  for (int i = 0; i < 2; ++i) {
    Cia402DriveStatus& d = drive_[i];
    const bool fresh = d.t_heartbeat_ns != 0 && now - d.t_heartbeat_ns <= cfg_.heartbeat_timeout_ms * kMsToNs;
    if (!fresh) return fail(Fault::kLinkLost);  // cannot enable a drive that is not there
    if (d.nmt != NmtState::kOperational) {
      if (auto s = bus_.send(encodeNmt(NmtCommand::kStart, nodes[i])); !s) return s;
    }
    d.heartbeat_lost = false;  // it is back: the explicit enable acknowledges the loss
  }
  tripped_ = false;  // an explicit enable acknowledges the fault: reset and bring up again
  const std::int64_t deadline = clock_.now_ns() + cfg_.open_timeout_ms * kMsToNs;
  for (;;) {
    const std::uint16_t cl = nextControlwordTowardsEnabled(drive_[0].state, last_cw_[0]);
    const std::uint16_t cr = nextControlwordTowardsEnabled(drive_[1].state, last_cw_[1]);
    if (auto s = sendBoth(cl, cr, 0, 0); !s) return s;
    // A whole 10 ms slice per step: a TPDO1 already in flight (answering an earlier SYNC) must
    // not be taken for this step's answer.
    const std::int64_t slice_end = clock_.now_ns() + 10 * kMsToNs;
    while (clock_.now_ns() < slice_end) {
      auto rx = bus_.receive(kPollSliceMs);
      if (rx) handle(*rx, clock_.now_ns());
      else if (rx.error() == Fault::kIo) return fail(Fault::kIo);
    }
    if (drive_[0].state == DriveState::kOperationEnabled && drive_[1].state == DriveState::kOperationEnabled) {
      tripped_ = false;
      want_enabled_ = true;
      return {};
    }
    if (clock_.now_ns() > deadline) return fail(Fault::kTimeout);
  }
}

Status Cia402Link::send(const WheelCommand& cmd) {
  if (!open_) return fail(Fault::kLinkLost);
  drain();
  checkHeartbeats(clock_.now_ns());
  if (!healthy()) {
    tripToQuickStop();
    return fail(Fault::kLinkLost);
  }
  const bool finite = detmath::isFinite(cmd.v_mps) && detmath::isFinite(cmd.w_radps);
  if (!want_enabled_ || !finite) {
    // Disabled: keep the SYNC running (TPDOs, odometry) with zero velocity, drives held disabled.
    // Non-finite: zero velocity, drives stay enabled, the caller hears about it.
    const std::uint16_t cw = want_enabled_ ? kCwEnableOperation : kCwDisableVoltage;
    auto s = sendBoth(cw, cw, 0, 0);
    if (!finite) return fail(Fault::kBadArgument);
    return s;
  }
  const WheelCounts w = wheelCountsFromTwist(cfg_.geometry, cmd.v_mps, cmd.w_radps);
  return sendBoth(kCwEnableOperation, kCwEnableOperation, w.left_cps, w.right_cps);
}

void Cia402Link::stopNow() {
  if (!open_) return;
  want_enabled_ = false;
  (void)sendBoth(kCwQuickStop, kCwQuickStop, 0, 0);
}

void Cia402Link::integrateOdometry() {
  if (!pos_new_[0] || !pos_new_[1]) return;
  pos_new_[0] = pos_new_[1] = false;
  const std::int32_t pl = drive_[0].position_counts, pr = drive_[1].position_counts;
  if (!odom_init_) {
    odom_pos_[0] = pl;
    odom_pos_[1] = pr;
    odom_init_ = true;
    return;
  }
  // Unsigned subtraction wraps correctly across the int32 boundary.
  const auto dl_c = static_cast<std::int32_t>(static_cast<std::uint32_t>(pl) - static_cast<std::uint32_t>(odom_pos_[0]));
  const auto dr_c = static_cast<std::int32_t>(static_cast<std::uint32_t>(pr) - static_cast<std::uint32_t>(odom_pos_[1]));
  odom_pos_[0] = pl;
  odom_pos_[1] = pr;
  const auto& g = cfg_.geometry;
  const double dl = metresFromCounts(g, dl_c * (g.invert_left ? -1.0 : 1.0));
  const double dr = metresFromCounts(g, dr_c * (g.invert_right ? -1.0 : 1.0));
  const double ds = 0.5 * (dl + dr);
  const double dth = (dr - dl) / g.track_width_m;
  const double mid = state_.theta_rad + 0.5 * dth;
  state_.x_m += ds * detmath::cos(mid);
  state_.y_m += ds * detmath::sin(mid);
  state_.theta_rad += dth;
}

Result<MotorState> Cia402Link::poll() {
  if (!open_) return fail(Fault::kLinkLost);
  const bool was_tripped = tripped_;
  drain();
  const std::int64_t now = clock_.now_ns();
  checkHeartbeats(now);
  if (tripped_ && !was_tripped) tripToQuickStop();  // quick stop on a new fault / heartbeat loss
  if (now - t_last_sync_ns_ >= cfg_.sync_period_ms * kMsToNs) {
    // SYNC producer while the caller only polls: TPDOs (status, odometry) keep coming.
    const std::uint16_t cw = tripped_ ? kCwQuickStop : want_enabled_ ? kCwEnableOperation : kCwDisableVoltage;
    if (tripped_ || !want_enabled_) (void)sendBoth(cw, cw, 0, 0);
    else if (auto c = bus_.send(encodeSync()); c) {
      ++syncs_;
      t_last_sync_ns_ = now;
    }
  }
  integrateOdometry();
  const BodyTwist t = twistFromWheelCounts(cfg_.geometry, drive_[0].velocity_cps, drive_[1].velocity_cps);
  state_.v_mps = static_cast<float>(t.v_mps);
  state_.w_radps = static_cast<float>(t.w_radps);
  state_.motors_enabled =
      drive_[0].state == DriveState::kOperationEnabled && drive_[1].state == DriveState::kOperationEnabled;
  state_.stall = ((drive_[0].statusword | drive_[1].statusword) & (1u << 11)) != 0;  // internal limit active
  const std::uint32_t mv = drive_[0].dc_link_mV < drive_[1].dc_link_mV ? drive_[0].dc_link_mV : drive_[1].dc_link_mV;
  state_.battery_V = static_cast<float>(mv) * 0.001f;  // the lower of the two drives' DC link
  if (!healthy()) return fail(Fault::kLinkLost);
  return state_;
}

void Cia402Link::close() {
  if (!open_) return;
  stopNow();
  (void)bus_.send(encodeNmt(NmtCommand::kPreOperational, 0));
  open_ = false;
}

}  // namespace ff::hal
