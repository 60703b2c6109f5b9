#pragma once
// MotorLink over ARCOS (Pioneer 3-DX) on a serial port or TCP (ArcosTransport).
//  - open(): transport open + handshake (SYNC0/1/2, CLOSE of a stale session, OPEN, CONFIG),
//    optional HOSTBAUD switch with fallback, optional SETV/SETRV/SETA/SETRA. Blocks up to
//    open_timeout_ms. Motors stay disabled until enableMotors(true).
//  - send(): VEL (mm/s) + RVEL (deg/s), or one VEL2; an unchanged setpoint goes out as PULSE.
//    Nothing is sent unless the caller calls send()/enableMotors()/stopNow(): a hung caller
//    means silence, and the robot's own watchdog (never relied upon) then stops it.
//  - at most one command every min_command_gap_ns (5 ms); frames queue in latest-value slots.
//  - poll(): non-blocking read + decode of SIPs into MotorState. No SIP for sip_timeout_ms, or a
//    transport error, takes the link down (Fault::kLinkLost / kIo); it then reopens with
//    exponential backoff from inside poll() without blocking. After a reopen the motors are
//    disabled and no setpoint is resent: motion never restarts on its own.
// Time: every reading and every wait goes through the injected Clock (LinuxClock on the robot,
// SimClock in tests and the simulator; with SimClock kAutoAdvance a wait jumps simulated time, so
// a whole handshake runs on one thread if the transport answers). Only the transport's own
// read/write timeouts (poll() on fds, in ms) are real time.
// Thread: one (the control thread) for every method. No allocation after open().
#include <array>
#include <cstdint>
#include <optional>

#include "footfollow/hal/arcos/decoder.hpp"
#include "footfollow/hal/arcos/handshake.hpp"
#include "footfollow/hal/arcos/odometry.hpp"
#include "footfollow/hal/arcos/tx_pacer.hpp"
#include "footfollow/hal/arcos_transport.hpp"
#include "footfollow/hal/clock.hpp"
#include "footfollow/hal/motor_link.hpp"

namespace ff::hal {

struct ArcosLinkConfig {
  arcos::HandshakeConfig handshake{};
  int open_timeout_ms = 5000;
  int host_baud = 0;               // 0: keep the port's speed; 19200..115200: try HOSTBAUD
  int host_baud_verify_ms = 900;   // no packet at the new speed within this: fall back
  bool use_vel2 = false;           // one VEL2 frame instead of VEL + RVEL (20 mm/s resolution)
  std::int64_t min_command_gap_ns = 5'000'000;
  int sip_timeout_ms = 500;        // SIP silence that takes the link down (5 SIP periods)
  bool auto_reopen = true;
  int reopen_backoff_min_ms = 100;
  int reopen_backoff_max_ms = 2000;
  int setpoint_refresh = 10;       // resend VEL/RVEL every Nth send() even when unchanged
  float max_v_mps = 1.2f;          // send() clamps to these
  float max_w_radps = 2.5f;
  // Sent after the handshake if > 0 (robot units; SETA/SETRA with a negative value set decel).
  int set_v_max_mmps = 0, set_rv_max_degps = 0;
  int set_accel_mmps2 = 0, set_decel_mmps2 = 0, set_rot_accel_degps2 = 0, set_rot_decel_degps2 = 0;
};

struct ArcosLinkStats {
  std::uint32_t opens = 0;          // successful handshakes (first open + reopens)
  std::uint32_t link_downs = 0;
  std::uint32_t reopen_attempts = 0;  // automatic reopen tries (backoff 100 ms doubling to 2 s)
  std::uint32_t stale_sessions_closed = 0;
  std::uint32_t host_baud_fallbacks = 0;
  std::uint32_t frames_sent = 0;
  std::uint32_t bad_sips = 0;
  std::int64_t min_tx_gap_ns = -1;  // smallest gap between two frames written (-1: < 2 sent)
};

class ArcosLink final : public MotorLink {
 public:
  ArcosLink(ArcosTransport& transport, Clock& clock, const ArcosLinkConfig& cfg = {});
  ~ArcosLink() override;
  ArcosLink(const ArcosLink&) = delete;
  ArcosLink& operator=(const ArcosLink&) = delete;

  [[nodiscard]] Status open() override;
  [[nodiscard]] Status enableMotors(bool on) override;
  [[nodiscard]] Status send(const WheelCommand& cmd) override;
  void stopNow() override;
  [[nodiscard]] Result<MotorState> poll() override;
  // Best effort: STOP, ENABLE 0, CLOSE (5 ms apart), then closes the transport.
  void close() override;

  [[nodiscard]] bool linkUp() const noexcept { return phase_ == Phase::kUp; }
  [[nodiscard]] Fault lastFault() const noexcept { return last_fault_; }
  [[nodiscard]] const arcos::RobotIdentity& identity() const noexcept { return handshake_.identity(); }
  // The robot's CONFIG packet from the last handshake (watchdog time, limits), if it sent one.
  [[nodiscard]] const std::optional<arcos::RobotConfig>& robotConfig() const noexcept { return handshake_.robotConfig(); }
  [[nodiscard]] const ArcosLinkStats& stats() const noexcept { return stats_; }
  [[nodiscard]] const arcos::DecoderStats& decoderStats() const noexcept { return decoder_.stats(); }
  [[nodiscard]] int lineBaud() const { return transport_.baud(); }

 private:
  enum class Phase : std::uint8_t { kClosed, kHandshake, kBaudSwitch, kUp, kDown };
  enum class BaudStep : std::uint8_t { kSend, kWaitSent, kSwitch, kVerify };

  void pump(std::int64_t now);
  void readAll(std::int64_t now);
  void onPacket(const arcos::PacketView& p, std::int64_t now);
  void flush(std::int64_t now);
  void writeFrame(const arcos::Frame& f, std::int64_t now);
  bool writeSpaced(const arcos::Frame& f);  // waits out the gap; for stop/close paths
  void waitUntil(std::int64_t t_ns);        // clock_.sleepUntil if t_ns is ahead
  void startConnect(std::int64_t now);
  void onHandshakeDone(std::int64_t now);
  void stepBaudSwitch(std::int64_t now);
  void goUp(std::int64_t now);
  void linkDown(Fault f, std::int64_t now);
  void pushOther(const arcos::Frame& f);
  [[nodiscard]] Status notUp() const;

  ArcosTransport& transport_;
  Clock& clock_;
  ArcosLinkConfig cfg_;
  Phase phase_ = Phase::kClosed;
  Fault last_fault_ = Fault::kNone;
  arcos::Decoder decoder_;
  arcos::Handshake handshake_;
  arcos::SipTracker tracker_;
  arcos::TxPacer pacer_;
  std::array<arcos::Frame, 8> fifo_{};
  std::size_t fifo_head_ = 0, fifo_len_ = 0;
  std::int64_t last_sip_ns_ = 0;
  std::int64_t reopen_at_ns_ = 0;
  int backoff_ms_ = 0;
  int base_baud_ = 0;
  BaudStep baud_step_ = BaudStep::kSend;
  std::int64_t baud_deadline_ns_ = 0;
  bool baud_got_packet_ = false;
  bool have_last_cmd_ = false;
  int last_v_mmps_ = 0, last_w_degps_ = 0, last_l_ = 0, last_r_ = 0;
  int sends_since_refresh_ = 0;
  std::int64_t last_write_ns_ = -1;
  ArcosLinkStats stats_{};
};

}  // namespace ff::hal
