// End to end over a pseudo-terminal: ArcosLink (hal/linux) against the fake Pioneer (hal/sim),
// both using the pure codec. Simulated time: link and fake run in lock-step on one SimClock
// (arcos_lockstep.hpp), so every time figure asserted here is exact, whatever the machine's load.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cstdio>
#include <string>

#include "arcos_lockstep.hpp"
#include "footfollow/hal/arcos/protocol.hpp"
#include "footfollow/hal/linux/arcos_link.hpp"
#include "footfollow/hal/linux/serial_port.hpp"
#include "footfollow/hal/sim/fake_pioneer.hpp"
#include "footfollow/hal/sim/sim_clock.hpp"

namespace ff::hal {
namespace {
ArcosLinkConfig testConfig() { return ArcosLinkConfig{}; }  // the defaults: time is simulated

using sim::FakePioneer;
using sim::FakePioneerConfig;
using test::ArcosSimRig;
using test::Wire;

std::string tempLinkPath(const char* tag) {
  return "/tmp/ff_arcos_" + std::string(tag) + "_" + std::to_string(::getpid());
}

// Polls the link for ms milliseconds of simulated time (every 5 ms); returns the last good state.
MotorState pollFor(ArcosSimRig& rig, int ms) {
  MotorState last{};
  const std::int64_t end = rig.now_ns() + std::int64_t{ms} * test::kMs;
  while (rig.now_ns() < end) {
    if (auto s = rig.link().poll()) last = *s;
    rig.advance(5);
  }
  return last;
}

// Drives at cmd for ms (send + poll every 20 ms, like the control tick).
MotorState driveFor(ArcosSimRig& rig, WheelCommand cmd, int ms) {
  MotorState last{};
  const std::int64_t end = rig.now_ns() + std::int64_t{ms} * test::kMs;
  while (rig.now_ns() < end) {
    (void)rig.link().send(cmd);
    if (auto s = rig.link().poll()) last = *s;
    rig.advance(20);
  }
  return last;
}

bool logHas(const FakePioneer& f, arcos::Cmd c, int arg, bool check_arg) {
  for (const auto& e : f.commands())
    if (e.cmd == static_cast<std::uint8_t>(c) && (!check_arg || (e.has_arg && e.arg == arg))) return true;
  return false;
}

TEST(ArcosPty, HandshakeVelocityOdometryAndCloseOnShutdown) {
  ArcosSimRig rig(Wire::kPty, testConfig(), {}, tempLinkPath("e2e"));
  FakePioneer& fake = rig.fake();
  ArcosLink& link = rig.link();
  ASSERT_TRUE(link.open()) << faultName(link.lastFault());
  EXPECT_STREQ(link.identity().subclass.data(), "p3dx-sh");
  ASSERT_TRUE(link.robotConfig().has_value());
  EXPECT_EQ(link.robotConfig()->watchdog_ms, 2000);
  std::printf("robot CONFIG: watchdog %d ms, TransVelMax %d mm/s, RotVelMax %d deg/s, TransAccel %d, TransDecel %d\n",
              link.robotConfig()->watchdog_ms, link.robotConfig()->trans_vel_max_mmps, link.robotConfig()->rot_vel_max_degps,
              link.robotConfig()->trans_accel_mmps2, link.robotConfig()->trans_decel_mmps2);
  EXPECT_TRUE(fake.truth().open);
  EXPECT_FALSE(fake.truth().motors_enabled);

  ASSERT_TRUE(link.enableMotors(true));
  MotorState s = pollFor(rig, 250);
  EXPECT_TRUE(fake.truth().motors_enabled);
  EXPECT_TRUE(s.motors_enabled);

  s = driveFor(rig, {0.3f, 0.0f}, 2000);
  EXPECT_NEAR(fake.truth().v_set_mps, 0.3, 1e-9);
  EXPECT_NEAR(fake.truth().v_mps, 0.3, 1e-6);
  EXPECT_TRUE(logHas(fake, arcos::Cmd::kVel, 300, true));
  EXPECT_TRUE(logHas(fake, arcos::Cmd::kRvel, 0, true));
  EXPECT_TRUE(logHas(fake, arcos::Cmd::kPulse, 0, false));  // unchanged setpoint -> PULSE
  EXPECT_NEAR(s.v_mps, 0.3f, 0.02f);
  // Odometry from SIPs tracks ground truth to within one SIP period of motion plus rounding.
  EXPECT_NEAR(s.x_m, fake.truth().x_m, 0.3 * 0.1 + 0.003);
  EXPECT_GT(s.x_m, 0.3);
  EXPECT_GE(s.packets, 20u);  // 2.25 s of 100 ms SIPs
  EXPECT_EQ(s.checksum_errors, 0u);
  EXPECT_NEAR(s.battery_V, 12.6f, 0.05f);

  link.stopNow();
  pollFor(rig, 1500);
  EXPECT_EQ(fake.truth().v_mps, 0.0);
  link.close();  // the lock-step hands the fake every byte before the port closes
  EXPECT_FALSE(fake.truth().open);
  EXPECT_FALSE(fake.truth().motors_enabled);
  const auto log = fake.commands();
  ASSERT_GE(log.size(), 3u);
  EXPECT_EQ(log.back().cmd, static_cast<std::uint8_t>(arcos::Cmd::kClose));
  EXPECT_EQ(log[log.size() - 2].cmd, static_cast<std::uint8_t>(arcos::Cmd::kEnable));
  EXPECT_EQ(log[log.size() - 2].arg, 0);
  // Close sequence 5 ms apart as the robot saw it (simulated time is exact).
  EXPECT_EQ(log.back().t_ns - log[log.size() - 2].t_ns, 5 * test::kMs);
}

TEST(ArcosPty, CommandsAreSpacedAtLeast5ms) {
  ArcosSimRig rig(Wire::kPty, testConfig());
  ArcosLink& link = rig.link();
  ASSERT_TRUE(link.open());
  ASSERT_TRUE(link.enableMotors(true));
  for (int i = 0; i < 100; ++i) {  // hammer: changing setpoints every 1 ms
    (void)link.send({0.001f * static_cast<float>(i), 0.01f * static_cast<float>(i % 7)});
    (void)link.poll();
    rig.advance(1);
  }
  pollFor(rig, 100);
  const auto log = rig.fake().commands();
  std::int64_t min_gap = INT64_MAX;
  for (std::size_t i = 1; i < log.size(); ++i) min_gap = std::min(min_gap, log[i].t_ns - log[i - 1].t_ns);
  std::printf("%u frames sent, smallest gap %.2f ms at the sender, %.2f ms as received (%zu commands)\n",
              link.stats().frames_sent, static_cast<double>(link.stats().min_tx_gap_ns) * 1e-6,
              static_cast<double>(min_gap) * 1e-6, log.size());
  EXPECT_GE(link.stats().min_tx_gap_ns, 5'000'000);
  // In lock-step the robot receives each frame at the time it was written, so the gap holds
  // at the receiver too.
  EXPECT_GE(min_gap, 5'000'000);
  EXPECT_GE(log.size(), 20u);  // 100 ms of hammering at one frame per 5 ms, plus the setup
  link.close();
}

TEST(ArcosPty, StillOpenRobotIsClosedAndReopened) {
  FakePioneerConfig cfg;
  cfg.start_open = true;  // a session left open by an earlier client
  ArcosSimRig rig(Wire::kPty, testConfig(), cfg);
  FakePioneer& fake = rig.fake();
  ArcosLink& link = rig.link();
  rig.advanceFakeOnly(150);  // it streams SIPs already
  ASSERT_TRUE(link.open()) << faultName(link.lastFault());
  EXPECT_GE(link.stats().stale_sessions_closed, 1u);
  const auto log = fake.commands();
  // Order seen by the robot: SYNC0 (answered by a SIP), CLOSE, then SYNC0 SYNC1 SYNC2 OPEN.
  int close_at = -1, open_at = -1;
  for (std::size_t i = 0; i < log.size(); ++i) {
    if (close_at < 0 && log[i].cmd == 2) close_at = static_cast<int>(i);
    if (close_at >= 0 && i + 3 < log.size() && log[i].cmd == 0 && log[i + 1].cmd == 1 && log[i + 2].cmd == 2 && log[i + 3].cmd == 1)
      open_at = static_cast<int>(i + 3);
  }
  EXPECT_GE(close_at, 1);
  EXPECT_GT(open_at, close_at);
  EXPECT_EQ(fake.truth().closes, 1u);
  EXPECT_EQ(fake.truth().opens, 1u);
  EXPECT_TRUE(fake.truth().open);
  link.close();
}

TEST(ArcosPty, OldArosSubclassUsesDistConv0485) {
  FakePioneerConfig cfg;
  cfg.subclass = "p3dx";
  ArcosSimRig rig(Wire::kPty, testConfig(), cfg);
  ArcosLink& link = rig.link();
  ASSERT_TRUE(link.open());
  EXPECT_DOUBLE_EQ(link.identity().dist_conv_mm, 0.485);
  ASSERT_TRUE(link.enableMotors(true));
  const MotorState s = driveFor(rig, {0.4f, 0.0f}, 1500);
  EXPECT_NEAR(s.x_m, rig.fake().truth().x_m, 0.4 * 0.1 + 0.003);
  EXPECT_GT(s.x_m, 0.2);
  link.close();
}

TEST(ArcosPty, GarbageAndCorruptSipsAreCountedAndSurvived) {
  ArcosSimRig rig(Wire::kPty, testConfig());
  ArcosLink& link = rig.link();
  ASSERT_TRUE(link.open());
  MotorState s = pollFor(rig, 300);
  const std::uint32_t before = s.packets;
  rig.fake().injectBytes({0x00, 0xFA, 0x13, 0xFA, 0xFB, 0x09, 0x32, 0x01});  // garbage + a torn frame
  rig.fake().withRobot([](sim::FakePioneerRobot& r) { r.setCorruptNextSip(); });
  s = pollFor(rig, 600);
  EXPECT_GE(s.checksum_errors, 1u);
  EXPECT_GE(s.packets, before + 3);
  EXPECT_TRUE(link.linkUp());
  link.close();
}

TEST(ArcosPty, HostBaudSwitchAndFallback) {
  {
    ArcosLinkConfig cfg = testConfig();
    cfg.host_baud = 38400;
    ArcosSimRig rig(Wire::kPty, cfg);  // the fake honours HOSTBAUD
    ArcosLink& link = rig.link();
    ASSERT_TRUE(link.open());
    EXPECT_EQ(link.lineBaud(), 38400);
    EXPECT_EQ(rig.fake().truth().robot_baud, 38400);
    EXPECT_EQ(link.stats().host_baud_fallbacks, 0u);
    EXPECT_GT(pollFor(rig, 400).packets, 2u);
    link.close();
  }
  {
    FakePioneerConfig fc;
    fc.honour_host_baud = false;  // ignores HOSTBAUD: nothing valid arrives at 38400
    ArcosLinkConfig cfg = testConfig();
    cfg.host_baud = 38400;
    ArcosSimRig rig(Wire::kPty, cfg, fc);
    ArcosLink& link = rig.link();
    ASSERT_TRUE(link.open());
    EXPECT_EQ(link.lineBaud(), 9600);
    EXPECT_EQ(link.stats().host_baud_fallbacks, 1u);
    EXPECT_GT(pollFor(rig, 400).packets, 2u);
    link.close();
  }
}

TEST(ArcosPty, ReopenAfterPtyClosedAndRecreatedNeverRestartsMotion) {
  const std::string path = tempLinkPath("replug");
  ArcosSimRig rig(Wire::kPty, testConfig(), {}, path);
  FakePioneer& fake = rig.fake();
  ArcosLink& link = rig.link();
  ASSERT_TRUE(link.open());
  ASSERT_TRUE(link.enableMotors(true));
  driveFor(rig, {0.2f, 0.1f}, 600);
  EXPECT_GT(fake.truth().v_mps, 0.05);

  rig.unplugPty();
  const std::int64_t t_unplug = rig.now_ns();
  Fault seen = Fault::kNone;
  while (rig.now_ns() - t_unplug < 1'000 * test::kMs) {
    auto r = link.poll();
    if (!r) {
      seen = r.error();
      break;
    }
    rig.advance(5);
  }
  const double detect_ms = static_cast<double>(rig.now_ns() - t_unplug) * 1e-6;
  std::printf("unplug detected after %.1f ms as %s\n", detect_ms, faultName(seen));
  EXPECT_TRUE(seen == Fault::kIo || seen == Fault::kLinkLost);
  EXPECT_FALSE(link.send({0.2f, 0.1f}).has_value());

  pollFor(rig, 700);  // the control loop keeps polling while unplugged
  // While unplugged the link retries with backoff (100, 200, 400 ms...), not on every poll.
  const std::uint32_t attempts = link.stats().reopen_attempts;
  std::printf("%u reopen attempts during 700 ms unplugged\n", attempts);
  EXPECT_GE(attempts, 2u);
  EXPECT_LE(attempts, 3u);
  ASSERT_TRUE(fake.openPty());  // replug: new pty, same symlink
  const std::int64_t t_replug = rig.now_ns();
  bool up = false;
  while (rig.now_ns() - t_replug < 5'000 * test::kMs) {
    if (link.poll()) {
      up = true;
      break;
    }
    rig.advance(5);
  }
  std::printf("reopened %.0f ms after replug (opens=%u)\n", static_cast<double>(rig.now_ns() - t_replug) * 1e-6,
              link.stats().opens);
  ASSERT_TRUE(up);
  EXPECT_EQ(link.stats().opens, 2u);
  EXPECT_LE(rig.now_ns() - t_replug, 2'100 * test::kMs);  // within one backoff (max 2 s) + handshake
  // The reopened session: motors disabled, no setpoint resent, robot stays still.
  const MotorState s = pollFor(rig, 500);
  EXPECT_FALSE(s.motors_enabled);
  EXPECT_FALSE(fake.truth().motors_enabled);
  EXPECT_EQ(fake.truth().v_set_mps, 0.0);
  link.close();
}

TEST(ArcosPty, NothingIsSentUnlessTheCallerSends) {
  // poll() alone never transmits (no keep-alive timer): a hung control loop means silence, and
  // the robot's own watchdog trips.
  ArcosSimRig rig(Wire::kPty, testConfig());
  FakePioneer& fake = rig.fake();
  ArcosLink& link = rig.link();
  ASSERT_TRUE(link.open());
  ASSERT_TRUE(link.enableMotors(true));
  driveFor(rig, {0.2f, 0.0f}, 400);
  pollFor(rig, 50);
  const std::size_t n = fake.commandCount();
  const MotorState s = pollFor(rig, 2500);
  EXPECT_EQ(fake.commandCount(), n);
  EXPECT_TRUE(fake.truth().watchdog_tripped);
  EXPECT_GE(s.packets, 25u);  // SIPs kept coming and were read
  link.stopNow();
  link.close();
}

TEST(ArcosPty, Vel2ModeDrivesBothWheels) {
  ArcosLinkConfig cfg = testConfig();
  cfg.use_vel2 = true;
  ArcosSimRig rig(Wire::kPty, cfg);
  FakePioneer& fake = rig.fake();
  ArcosLink& link = rig.link();
  ASSERT_TRUE(link.open());
  ASSERT_TRUE(link.enableMotors(true));
  const MotorState s = driveFor(rig, {0.2f, 0.2f}, 2500);
  // VEL2 has 20 mm/s wheel steps: L = 200 - 35.7 -> 160, R = 200 + 35.7 -> 240 mm/s.
  EXPECT_NEAR(fake.truth().v_set_mps, 0.2, 1e-9);
  EXPECT_NEAR(fake.truth().w_set_radps, 40 * 0.0056, 1e-9);
  EXPECT_TRUE(logHas(fake, arcos::Cmd::kVel2, (8 << 8) | 12, true));
  EXPECT_NEAR(s.v_mps, 0.2f, 0.02f);
  EXPECT_GT(s.w_radps, 0.15f);
  link.close();
}

TEST(ArcosPty, MissingDeviceFailsFast) {
  SerialPort port("/tmp/ff_arcos_no_such_device");
  SimClock clock(SimClock::Mode::kAutoAdvance);
  ArcosLinkConfig cfg;
  cfg.open_timeout_ms = 300;
  ArcosLink link(port, clock, cfg);
  EXPECT_EQ(link.open().error(), Fault::kIo);
  EXPECT_LT(clock.now_ns(), 300 * test::kMs);  // failed at once, not after the timeout
  EXPECT_FALSE(link.poll().has_value());
  link.stopNow();  // best effort, no crash
}

TEST(ArcosPty, SilentDeviceTimesOut) {
  FakePioneer fake;  // pty exists but nobody services it: no replies
  ASSERT_TRUE(fake.openPty());
  SerialPort port(fake.devicePath());
  SimClock clock(SimClock::Mode::kAutoAdvance);
  ArcosLinkConfig cfg;
  cfg.open_timeout_ms = 700;
  ArcosLink link(port, clock, cfg);
  const std::int64_t t0 = clock.now_ns();
  auto r = link.open();
  const double ms = static_cast<double>(clock.now_ns() - t0) * 1e-6;
  ASSERT_FALSE(r.has_value());
  EXPECT_EQ(r.error(), Fault::kTimeout);
  EXPECT_GE(ms, 700.0);  // simulated time: the timeout exactly, plus the last 1 ms wait
  EXPECT_LE(ms, 702.0);
}

}  // namespace
}  // namespace ff::hal
