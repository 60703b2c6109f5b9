// ArcosLink over TCP (loopback only) against the fake Pioneer's TCP server, in lock-step on one
// SimClock (arcos_lockstep.hpp): the time figures are simulated time, exact under any load.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "arcos_lockstep.hpp"
#include "footfollow/hal/linux/arcos_link.hpp"
#include "footfollow/hal/linux/tcp_stream.hpp"
#include "footfollow/hal/sim/fake_pioneer.hpp"
#include "footfollow/hal/sim/sim_clock.hpp"

namespace ff::hal {
namespace {
using test::ArcosSimRig;
using test::Wire;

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

TEST(ArcosTcp, HandshakeDriveOdometryClose) {
  ArcosSimRig rig(Wire::kTcp);
  sim::FakePioneer& fake = rig.fake();
  ArcosLink& link = rig.link();
  ASSERT_TRUE(link.open()) << faultName(link.lastFault());
  EXPECT_STREQ(link.identity().subclass.data(), "p3dx-sh");
  EXPECT_EQ(link.lineBaud(), 0);  // not a serial line: no HOSTBAUD
  ASSERT_TRUE(link.enableMotors(true));
  const MotorState s = driveFor(rig, {0.25f, 0.2f}, 2000);
  EXPECT_NEAR(fake.truth().v_mps, 0.25, 1e-6);
  EXPECT_NEAR(fake.truth().w_radps, 0.2, 0.01);  // RVEL is whole deg/s: 11 deg/s = 0.192 rad/s
  EXPECT_GE(s.packets, 18u);
  EXPECT_NEAR(s.theta_rad, std::remainder(fake.truth().theta_rad, 2 * 3.14159265358979), 0.05);
  EXPECT_GT(s.w_radps, 0.15f);  // CCW positive, from the SIP's rotational-velocity tail
  link.close();  // the lock-step hands the fake every byte before the socket closes
  EXPECT_FALSE(fake.truth().open);
  EXPECT_EQ(fake.commands().back().cmd, 2);  // CLOSE
}

TEST(ArcosTcp, DroppedConnectionIsReportedAndReopened) {
  ArcosSimRig rig(Wire::kTcp);
  ArcosLink& link = rig.link();
  ASSERT_TRUE(link.open());
  rig.dropTcpClient();
  // The end of stream reaches the link through the kernel's loopback, asynchronously: give it up
  // to 10 s of wall time (one 5 ms simulated step per poll), the figure is not timing.
  Fault seen = Fault::kNone;
  const std::int64_t wall_end = monotonicNowNs() + 10'000 * test::kMs;
  while (seen == Fault::kNone && monotonicNowNs() < wall_end) {
    if (auto r = link.poll(); !r) seen = r.error();
    rig.advance(5);
  }
  EXPECT_EQ(seen, Fault::kIo);
  const std::int64_t t_down = rig.now_ns();
  bool up = false;
  while (!up && rig.now_ns() - t_down < 3'000 * test::kMs) {
    up = link.poll().has_value();
    rig.advance(5);
  }
  EXPECT_TRUE(up);
  EXPECT_EQ(link.stats().opens, 2u);
  EXPECT_EQ(link.stats().reopen_attempts, 1u);  // the first retry (100 ms backoff) succeeds
  link.close();
}

TEST(ArcosTcp, NoServerIsAnErrorNotAHang) {
  TcpStream tcp("127.0.0.1", 1);  // nothing listens on port 1
  SimClock clock(SimClock::Mode::kAutoAdvance);
  ArcosLinkConfig cfg;
  cfg.open_timeout_ms = 500;
  ArcosLink link(tcp, clock, cfg);
  auto r = link.open();
  EXPECT_FALSE(r.has_value());
  EXPECT_LT(clock.now_ns(), 500 * test::kMs);  // refused at once, not after the open timeout
  EXPECT_FALSE(link.send({0.1f, 0.0f}).has_value());
  EXPECT_FALSE(link.poll().has_value());
}

}  // namespace
}  // namespace ff::hal
