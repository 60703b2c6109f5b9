#include "footfollow/hal/linux/arcos_link.hpp"

#include <algorithm>
#include <cmath>

#include "footfollow/core/detmath.hpp"
#include "footfollow/hal/arcos/sip.hpp"

namespace ff::hal {
namespace {
using arcos::Frame;
using arcos::TxSlot;
constexpr std::int64_t kMs = 1'000'000;

int roundToInt(double x) { return static_cast<int>(x < 0 ? x - 0.5 : x + 0.5); }
}  // namespace

ArcosLink::ArcosLink(ArcosTransport& transport, Clock& clock, const ArcosLinkConfig& cfg)
    : transport_(transport), clock_(clock), cfg_(cfg), handshake_(cfg.handshake), pacer_(cfg.min_command_gap_ns) {}

void ArcosLink::waitUntil(std::int64_t t_ns) {
  if (t_ns > clock_.now_ns()) clock_.sleepUntil(t_ns);
}

ArcosLink::~ArcosLink() { close(); }

Status ArcosLink::notUp() const {
  if (phase_ == Phase::kUp) return {};
  return fail(last_fault_ == Fault::kNone ? Fault::kLinkLost : last_fault_);
}

void ArcosLink::pushOther(const Frame& f) {
  if (fifo_len_ == fifo_.size()) return;  // cannot happen with the sequences used here
  fifo_[(fifo_head_ + fifo_len_) % fifo_.size()] = f;
  ++fifo_len_;
}

void ArcosLink::writeFrame(const Frame& f, std::int64_t now) {
  if (!transport_.isOpen()) return;
  const std::int64_t t_write = clock_.now_ns();
  if (last_write_ns_ >= 0 && (stats_.min_tx_gap_ns < 0 || t_write - last_write_ns_ < stats_.min_tx_gap_ns))
    stats_.min_tx_gap_ns = t_write - last_write_ns_;
  last_write_ns_ = t_write;
  pacer_.noteSent(t_write);
  auto w = transport_.write(f.bytes(), 20);
  ++stats_.frames_sent;
  if (!w) {
    linkDown(Fault::kIo, now);
    return;
  }
  if (phase_ == Phase::kBaudSwitch && baud_step_ == BaudStep::kWaitSent && f.id() == static_cast<std::uint8_t>(arcos::Cmd::kHostBaud)) {
    baud_step_ = BaudStep::kSwitch;
    baud_deadline_ns_ = now + 10 * kMs;  // ARIA waits 10 ms before switching its side
  }
}

bool ArcosLink::writeSpaced(const Frame& f) {
  waitUntil(pacer_.readyAt());  // at most one gap (5 ms)
  const std::int64_t t = clock_.now_ns();
  if (last_write_ns_ >= 0 && (stats_.min_tx_gap_ns < 0 || t - last_write_ns_ < stats_.min_tx_gap_ns))
    stats_.min_tx_gap_ns = t - last_write_ns_;
  last_write_ns_ = t;
  pacer_.noteSent(t);
  ++stats_.frames_sent;
  return transport_.write(f.bytes(), 20).has_value();
}

void ArcosLink::flush(std::int64_t now) {
  if (!pacer_.pending(TxSlot::kOther) && fifo_len_ > 0) {
    pacer_.put(TxSlot::kOther, fifo_[fifo_head_]);
    fifo_head_ = (fifo_head_ + 1) % fifo_.size();
    --fifo_len_;
  }
  // A fresh timestamp: `now` may be stale by the time we get here (preemption), and the 5 ms gap
  // must hold between actual writes.
  (void)now;
  const std::int64_t t = clock_.now_ns();
  if (auto f = pacer_.next(t)) writeFrame(*f, t);
}

void ArcosLink::onPacket(const arcos::PacketView& p, std::int64_t now) {
  if (phase_ == Phase::kHandshake) {
    handshake_.onPacket(p, now);
    return;
  }
  if (phase_ == Phase::kBaudSwitch && baud_step_ == BaudStep::kVerify) baud_got_packet_ = true;
  if (phase_ != Phase::kUp && phase_ != Phase::kBaudSwitch) return;
  if (arcos::isStandardSip(p.id)) {
    auto sip = arcos::parseSip(p);
    if (!sip) {
      ++stats_.bad_sips;
      return;
    }
    tracker_.update(*sip, now);
    last_sip_ns_ = now;
  }
}

void ArcosLink::readAll(std::int64_t now) {
  std::array<std::uint8_t, 256> buf{};
  for (int i = 0; i < 32 && transport_.isOpen(); ++i) {
    auto n = transport_.read(buf, 0);
    if (!n) {
      linkDown(Fault::kIo, now);
      return;
    }
    if (*n == 0) return;
    decoder_.feed(std::span<const std::uint8_t>(buf.data(), *n), [&](const arcos::PacketView& p) { onPacket(p, now); });
  }
}

void ArcosLink::startConnect(std::int64_t now) {
  if (base_baud_ > 0 && transport_.baud() != base_baud_) (void)transport_.setBaud(base_baud_);
  if (auto o = transport_.open(); !o) {
    linkDown(o.error() == Fault::kBadArgument ? Fault::kBadArgument : Fault::kIo, now);
    return;
  }
  if (base_baud_ == 0) base_baud_ = transport_.baud();
  decoder_.reset();
  pacer_.clearAll();
  fifo_len_ = 0;
  have_last_cmd_ = false;
  phase_ = Phase::kHandshake;
  handshake_.start(now);
}

void ArcosLink::onHandshakeDone(std::int64_t now) {
  stats_.stale_sessions_closed += static_cast<std::uint32_t>(handshake_.staleSessionsClosed());
  tracker_.reset(handshake_.identity().dist_conv_mm);
  last_sip_ns_ = now;
  const int code = arcos::hostBaudCode(cfg_.host_baud);
  const bool can = handshake_.robotConfig() && handshake_.robotConfig()->canChangeBaud();
  if (cfg_.host_baud > 0 && code >= 0 && transport_.baud() > 0 && transport_.baud() != cfg_.host_baud && can) {
    phase_ = Phase::kBaudSwitch;
    baud_step_ = BaudStep::kSend;
    return;
  }
  goUp(now);
}

void ArcosLink::stepBaudSwitch(std::int64_t now) {
  switch (baud_step_) {
    case BaudStep::kSend:
      pushOther(arcos::hostBaud(arcos::hostBaudCode(cfg_.host_baud)));
      baud_step_ = BaudStep::kWaitSent;
      break;
    case BaudStep::kWaitSent: break;  // writeFrame() advances
    case BaudStep::kSwitch:
      if (now < baud_deadline_ns_) break;
      if (!transport_.setBaud(cfg_.host_baud)) {
        linkDown(Fault::kIo, now);
        return;
      }
      decoder_.reset();
      baud_got_packet_ = false;
      pacer_.put(TxSlot::kPulse, arcos::pulse());
      baud_step_ = BaudStep::kVerify;
      baud_deadline_ns_ = now + std::int64_t{cfg_.host_baud_verify_ms} * kMs;
      break;
    case BaudStep::kVerify:
      if (baud_got_packet_) {
        goUp(now);
      } else if (now >= baud_deadline_ns_) {
        ++stats_.host_baud_fallbacks;
        (void)transport_.setBaud(base_baud_);
        decoder_.reset();
        goUp(now);
      }
      break;
  }
}

void ArcosLink::goUp(std::int64_t now) {
  if (cfg_.set_v_max_mmps > 0) pushOther(arcos::setV(cfg_.set_v_max_mmps));
  if (cfg_.set_rv_max_degps > 0) pushOther(arcos::setRv(cfg_.set_rv_max_degps));
  if (cfg_.set_accel_mmps2 > 0) pushOther(arcos::setA(cfg_.set_accel_mmps2));
  if (cfg_.set_decel_mmps2 > 0) pushOther(arcos::setA(-cfg_.set_decel_mmps2));
  if (cfg_.set_rot_accel_degps2 > 0) pushOther(arcos::setRa(cfg_.set_rot_accel_degps2));
  if (cfg_.set_rot_decel_degps2 > 0) pushOther(arcos::setRa(-cfg_.set_rot_decel_degps2));
  phase_ = Phase::kUp;
  last_fault_ = Fault::kNone;
  last_sip_ns_ = now;
  backoff_ms_ = 0;
  ++stats_.opens;
}

void ArcosLink::linkDown(Fault f, std::int64_t now) {
  if (phase_ == Phase::kClosed) {
    last_fault_ = f;
    return;
  }
  if (phase_ != Phase::kDown) ++stats_.link_downs;  // a failed reopen only lengthens the backoff
  if (phase_ == Phase::kUp && f == Fault::kLinkLost && transport_.isOpen()) {
    // The robot went silent but the port is fine: make its last setpoint zero, so that if its
    // watchdog resumes the last setpoint when traffic returns, that setpoint is a stop.
    for (const Frame& fr : {arcos::stop(), arcos::vel(0), arcos::rvel(0)})
      if (!writeSpaced(fr)) break;
  }
  transport_.close();
  phase_ = Phase::kDown;
  last_fault_ = f;
  pacer_.clearAll();
  fifo_len_ = 0;
  have_last_cmd_ = false;
  backoff_ms_ = backoff_ms_ == 0 ? cfg_.reopen_backoff_min_ms : std::min(backoff_ms_ * 2, cfg_.reopen_backoff_max_ms);
  reopen_at_ns_ = now + std::int64_t{backoff_ms_} * kMs;
}

void ArcosLink::pump(std::int64_t now) {
  if (phase_ == Phase::kDown && cfg_.auto_reopen && now >= reopen_at_ns_) {
    ++stats_.reopen_attempts;
    startConnect(now);
  }
  if (phase_ == Phase::kClosed || phase_ == Phase::kDown) return;
  readAll(now);
  if (phase_ == Phase::kHandshake) {
    handshake_.onTime(now);
    if (fifo_len_ == 0 && !pacer_.pending(TxSlot::kOther))
      if (auto f = handshake_.takeTx()) pushOther(*f);
    if (handshake_.done() && fifo_len_ == 0 && !pacer_.pending(TxSlot::kOther)) {
      onHandshakeDone(now);
    } else if (handshake_.failed()) {
      if (auto f = handshake_.takeTx()) (void)writeSpaced(*f);  // e.g. CLOSE to an unsupported robot
      linkDown(handshake_.fault(), now);
      return;
    }
  }
  if (phase_ == Phase::kBaudSwitch) stepBaudSwitch(now);
  if (phase_ == Phase::kDown) return;
  flush(now);
  if (phase_ == Phase::kUp && now - last_sip_ns_ > std::int64_t{cfg_.sip_timeout_ms} * kMs) linkDown(Fault::kLinkLost, now);
}

Status ArcosLink::open() {
  if (phase_ == Phase::kUp) return {};
  const std::int64_t t0 = clock_.now_ns();
  const std::int64_t deadline = t0 + std::int64_t{cfg_.open_timeout_ms} * kMs;
  const bool reopen = cfg_.auto_reopen;
  cfg_.auto_reopen = false;  // open() reports failure instead of retrying forever
  backoff_ms_ = 0;
  last_fault_ = Fault::kNone;
  phase_ = Phase::kDown;  // so that linkDown() during startConnect only records the fault
  startConnect(t0);
  while (phase_ != Phase::kUp && phase_ != Phase::kDown) {
    const std::int64_t now = clock_.now_ns();
    if (now > deadline) {
      transport_.close();
      phase_ = Phase::kDown;
      last_fault_ = Fault::kTimeout;
      break;
    }
    pump(now);
    waitUntil(clock_.now_ns() + 1 * kMs);
  }
  cfg_.auto_reopen = reopen;
  if (phase_ == Phase::kUp) {
    // Drain the setup commands before returning, so that the caller's first send() is not queued.
    while (fifo_len_ > 0 || pacer_.pending()) {
      const std::int64_t now = clock_.now_ns();
      pump(now);
      if (phase_ != Phase::kUp) break;
      waitUntil(clock_.now_ns() + 1 * kMs);
    }
    if (phase_ == Phase::kUp) return {};
  }
  phase_ = Phase::kClosed;
  transport_.close();
  return fail(last_fault_ == Fault::kNone ? Fault::kIo : last_fault_);
}

Status ArcosLink::enableMotors(bool on) {
  if (auto s = notUp(); !s) return s;
  if (!on) pacer_.clearMotion();
  // Latest value wins: an ENABLE still queued is replaced, so repeated calls cannot fill the FIFO.
  bool replaced = false;
  for (std::size_t i = 0; i < fifo_len_; ++i) {
    Frame& q = fifo_[(fifo_head_ + i) % fifo_.size()];
    if (q.id() == static_cast<std::uint8_t>(arcos::Cmd::kEnable)) {
      q = arcos::enable(on);
      replaced = true;
    }
  }
  if (!replaced) pushOther(arcos::enable(on));
  have_last_cmd_ = false;
  flush(clock_.now_ns());
  return notUp();
}

Status ArcosLink::send(const WheelCommand& cmd) {
  const std::int64_t now = clock_.now_ns();
  if (auto s = notUp(); !s) return s;
  const bool finite = detmath::isFinite(cmd.v_mps) && detmath::isFinite(cmd.w_radps);
  const float v = finite ? std::clamp(cmd.v_mps, -cfg_.max_v_mps, cfg_.max_v_mps) : 0.0f;
  const float w = finite ? std::clamp(cmd.w_radps, -cfg_.max_w_radps, cfg_.max_w_radps) : 0.0f;
  const int v_mmps = roundToInt(double{v} * 1000.0);
  const int w_degps = roundToInt(double{w} * (180.0 / detmath::kPi));
  const bool refresh = !have_last_cmd_ || ++sends_since_refresh_ >= cfg_.setpoint_refresh;
  if (cfg_.use_vel2) {
    const double half_mm = double{w} / arcos::kDiffConv_radpmm;  // (R - L) / 2 in mm/s
    const int l = roundToInt((v_mmps - half_mm) / arcos::kVel2Divisor_mmps);
    const int r = roundToInt((v_mmps + half_mm) / arcos::kVel2Divisor_mmps);
    if (refresh || l != last_l_ || r != last_r_) pacer_.put(TxSlot::kVel, arcos::vel2(l, r));
    else pacer_.put(TxSlot::kPulse, arcos::pulse());
    last_l_ = l;
    last_r_ = r;
  } else {
    const bool dv = refresh || v_mmps != last_v_mmps_;
    const bool dw = refresh || w_degps != last_w_degps_;
    if (dv) pacer_.put(TxSlot::kVel, arcos::vel(v_mmps));
    if (dw) pacer_.put(TxSlot::kRvel, arcos::rvel(w_degps));
    if (!dv && !dw) pacer_.put(TxSlot::kPulse, arcos::pulse());
  }
  if (refresh) sends_since_refresh_ = 0;
  last_v_mmps_ = v_mmps;
  last_w_degps_ = w_degps;
  have_last_cmd_ = true;
  flush(now);
  if (!finite) return fail(Fault::kBadArgument);
  return notUp();
}

void ArcosLink::stopNow() {
  if (!transport_.isOpen()) return;
  pacer_.clearMotion();
  pacer_.put(TxSlot::kUrgent, arcos::stop());
  pacer_.put(TxSlot::kVel, cfg_.use_vel2 ? arcos::vel2(0, 0) : arcos::vel(0));
  if (!cfg_.use_vel2) pacer_.put(TxSlot::kRvel, arcos::rvel(0));
  last_v_mmps_ = last_w_degps_ = last_l_ = last_r_ = 0;
  have_last_cmd_ = true;
  sends_since_refresh_ = 0;
  // STOP goes out now: wait out the rest of the 5 ms gap if needed (at most 5 ms).
  waitUntil(pacer_.readyAt());
  const std::int64_t t = clock_.now_ns();
  if (auto f = pacer_.next(t)) writeFrame(*f, t);
}

Result<MotorState> ArcosLink::poll() {
  pump(clock_.now_ns());
  if (auto s = notUp(); !s) return fail(s.error());
  MotorState st = tracker_.state();
  st.checksum_errors = decoder_.stats().checksum_errors;
  return st;
}

void ArcosLink::close() {
  if (transport_.isOpen() && (phase_ == Phase::kUp || phase_ == Phase::kBaudSwitch)) {
    const Frame seq[] = {arcos::stop(), arcos::vel(0), arcos::rvel(0), arcos::enable(false), arcos::close()};
    for (const Frame& f : seq)
      if (!writeSpaced(f)) break;
  }
  transport_.close();
  pacer_.clearAll();
  fifo_len_ = 0;
  phase_ = Phase::kClosed;
}

}  // namespace ff::hal
