// LightSensor contract: one suite (LightSensorContract) over every LightSensor in hal/: the IIO
// backend on a fake sysfs tree and the simulated world's meter, on a SimClock. Beside it, the
// IIO backend's own checks (IioLightSensorBackend): value parsing (incl. malformed values),
// device discovery, and the lock-free poller's stale/failed reporting.
// (platform/programs/footfollow/sim_devices.hpp ConstantLight is a program-local stand-in that
// this suite, which links only hal/, cannot reach.)
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <functional>
#include <memory>
#include <string>
#include <thread>

#include "footfollow/hal/linux/iio_light_sensor.hpp"
#include "footfollow/hal/linux/iio_light_sensor_poller.hpp"
#include "footfollow/hal/linux/linux_clock.hpp"
#include "footfollow/hal/sim/fake_iio.hpp"
#include "footfollow/hal/sim/sim_clock.hpp"
#include "footfollow/hal/sim/world/world_light_sensor.hpp"

namespace ff::hal {
namespace {

// What the contract needs from a backend: the sensor, its clock, and a way to make it bright/dark.
class LightRig {
 public:
  virtual ~LightRig() = default;
  virtual LightSensor& sensor() = 0;
  virtual void setBright() = 0;  // about 27 lx
  virtual void setDark() = 0;    // about 2 lx
  SimClock clock{SimClock::Mode::kStepped, 1'000'000'000};
};

class IioRig final : public LightRig {
 public:
  IioRig() {
    tree_.addDevice(0, "bh1750");
    setBright();
    IioLightSensorConfig c;
    c.sysfs_root = tree_.root();
    sensor_ = std::make_unique<IioLightSensor>(c, clock);
  }
  LightSensor& sensor() override { return *sensor_; }
  void setBright() override { tree_.write(0, "in_illuminance_input", "27.4\n"); }
  void setDark() override { tree_.write(0, "in_illuminance_input", "1.8\n"); }

 private:
  sim::FakeIioTree tree_;
  std::unique_ptr<IioLightSensor> sensor_;
};

// The world's meter on the Fig. 7 corridor: lit at x = 2 m, dark at x = 25 m.
class WorldRig final : public LightRig {
 public:
  WorldRig()
      : il_(*world::Illumination::create(world::IlluminationConfig{})),
        sensor_(il_, clock, pose_, *world::LightSensorModel::create(world::LightSensorConfig{})) {}
  LightSensor& sensor() override { return sensor_; }
  void setBright() override { pose_.x_m = 2.0; }
  void setDark() override { pose_.x_m = 25.0; }

 private:
  struct Place final : world::PoseSource {
    double x_m = 2.0;
    world::Pose2 robotPose(std::int64_t) const override { return world::Pose2{x_m, 0.0, 0.0}; }
  };
  world::Illumination il_;
  Place pose_;
  world::WorldLightSensor sensor_;
};

struct LightRigFactory {
  const char* name;
  std::function<std::unique_ptr<LightRig>()> make;
};

class LightSensorContract : public ::testing::TestWithParam<LightRigFactory> {
 protected:
  void SetUp() override { rig_ = GetParam().make(); }
  LightSensor& sensor() { return rig_->sensor(); }
  std::unique_ptr<LightRig> rig_;
};

TEST_P(LightSensorContract, ReadBeforeOpenIsAnIoError) {
  auto r = sensor().read();
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error(), Fault::kIo);
}

TEST_P(LightSensorContract, ReadingIsFiniteNonNegativeAndStampedWithTheClock) {
  ASSERT_TRUE(sensor().open());
  rig_->clock.advanceTo(3'000'000'000);
  auto r = sensor().read();
  ASSERT_TRUE(r);
  EXPECT_TRUE(std::isfinite(r->illuminance_lx));
  EXPECT_GE(r->illuminance_lx, 0.0f);
  EXPECT_EQ(r->t_ns, 3'000'000'000);  // the injected clock, at the read
  rig_->clock.advanceTo(3'500'000'000);
  auto r2 = sensor().read();
  ASSERT_TRUE(r2);
  EXPECT_EQ(r2->t_ns, 3'500'000'000);
}

TEST_P(LightSensorContract, ReadingFollowsTheLight) {
  ASSERT_TRUE(sensor().open());
  rig_->setBright();
  auto bright = sensor().read();
  rig_->clock.advanceBy(200'000'000);
  rig_->setDark();
  auto dark = sensor().read();
  ASSERT_TRUE(bright && dark);
  EXPECT_NEAR(bright->illuminance_lx, 27.4f, 1.0f);
  EXPECT_NEAR(dark->illuminance_lx, 1.8f, 0.3f);
}

TEST_P(LightSensorContract, CloseThenReadFailsAndReopenWorks) {
  ASSERT_TRUE(sensor().open());
  ASSERT_TRUE(sensor().read());
  sensor().close();
  auto r = sensor().read();
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error(), Fault::kIo);
  ASSERT_TRUE(sensor().open());
  EXPECT_TRUE(sensor().read());
}

INSTANTIATE_TEST_SUITE_P(
    Backends, LightSensorContract,
    ::testing::Values(LightRigFactory{"IioLightSensor", [] { return std::unique_ptr<LightRig>(new IioRig); }},
                      LightRigFactory{"WorldLightSensor", [] { return std::unique_ptr<LightRig>(new WorldRig); }}),
    [](const ::testing::TestParamInfo<LightRigFactory>& i) { return std::string(i.param.name); });

class IioLightSensorBackend : public ::testing::Test {
 protected:
  IioLightSensorConfig cfg() const {
    IioLightSensorConfig c;
    c.sysfs_root = tree_.root();
    return c;
  }
  sim::FakeIioTree tree_;
  LinuxClock clock_;
};

TEST_F(IioLightSensorBackend, ReadsProcessedIlluminance) {
  tree_.addDevice(0, "bh1750");
  tree_.write(0, "in_illuminance_input", "123.5\n");
  IioLightSensor s(cfg(), clock_);
  ASSERT_TRUE(s.open());
  EXPECT_TRUE(s.usesProcessedInput());
  auto r = s.read();
  ASSERT_TRUE(r);
  EXPECT_FLOAT_EQ(r->illuminance_lx, 123.5f);
  EXPECT_GT(r->t_ns, 0);
  tree_.write(0, "in_illuminance_input", "7\n");  // light falls
  auto r2 = s.read();
  ASSERT_TRUE(r2);
  EXPECT_FLOAT_EQ(r2->illuminance_lx, 7.0f);
  EXPECT_GE(r2->t_ns, r->t_ns);
}

TEST_F(IioLightSensorBackend, RawTimesScalePlusOffsetPerIioAbi) {
  tree_.addDevice(2, "veml7700");
  tree_.write(2, "in_illuminance_raw", "1000\n");
  tree_.write(2, "in_illuminance_scale", "0.057600\n");
  IioLightSensor s(cfg(), clock_);
  ASSERT_TRUE(s.open());
  EXPECT_FALSE(s.usesProcessedInput());
  auto r = s.read();
  ASSERT_TRUE(r);
  EXPECT_NEAR(r->illuminance_lx, 57.6f, 1e-3f);
  tree_.write(2, "in_illuminance_offset", "-10\n");
  IioLightSensor s2(cfg(), clock_);  // the offset file is found at open()
  ASSERT_TRUE(s2.open());
  auto r2 = s2.read();
  ASSERT_TRUE(r2);
  EXPECT_NEAR(r2->illuminance_lx, (1000.0f - 10.0f) * 0.0576f, 1e-3f);
}

TEST_F(IioLightSensorBackend, PicksTheDeviceWithAnIlluminanceChannel) {
  tree_.addDevice(0, "accel");
  tree_.write(0, "in_accel_x_raw", "5\n");
  tree_.addDevice(1, "tsl2591");
  tree_.write(1, "in_illuminance_input", "42\n");
  IioLightSensor s(cfg(), clock_);
  ASSERT_TRUE(s.open());
  EXPECT_NE(s.devicePath().find("iio:device1"), std::string_view::npos);
  IioLightSensorConfig named = cfg();
  named.device = "iio:device0";
  IioLightSensor s0(named, clock_);
  EXPECT_EQ(s0.open().error(), Fault::kUnsupported);
}

TEST_F(IioLightSensorBackend, NoDeviceOrNoRoot) {
  IioLightSensor s(cfg(), clock_);
  EXPECT_EQ(s.open().error(), Fault::kUnsupported);
  IioLightSensorConfig c = cfg();
  c.sysfs_root = tree_.root() + "/missing";
  IioLightSensor s2(c, clock_);
  EXPECT_EQ(s2.open().error(), Fault::kIo);
  EXPECT_EQ(s2.read().error(), Fault::kIo);  // read before a successful open
}

TEST_F(IioLightSensorBackend, MalformedValuesAreProtocolErrors) {
  tree_.addDevice(0, "opt3001");
  tree_.write(0, "in_illuminance_input", "1\n");
  IioLightSensor s(cfg(), clock_);
  ASSERT_TRUE(s.open());
  for (const char* bad : {"", "\n", "abc\n", "12.3.4\n", "nan\n", "inf\n", "-5\n", "1e400\n", "12 lux\n",
                          "0x10\n", "999999999\n"}) {
    tree_.write(0, "in_illuminance_input", bad);
    auto r = s.read();
    ASSERT_FALSE(r) << "accepted '" << bad << "'";
    EXPECT_EQ(r.error(), Fault::kProtocol) << bad;
  }
  tree_.write(0, "in_illuminance_input", "0\n");  // darkness is a valid reading
  EXPECT_TRUE(s.read());
}

TEST_F(IioLightSensorBackend, VanishedDeviceIsAnIoError) {
  tree_.addDevice(0, "bh1750");
  tree_.write(0, "in_illuminance_input", "10\n");
  IioLightSensor s(cfg(), clock_);
  ASSERT_TRUE(s.open());
  tree_.removeDevice(0);
  auto r = s.read();
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error(), Fault::kIo);
}

TEST(IioParse, AcceptsSysfsNumberFormats) {
  EXPECT_EQ(parseIioValue("0\n"), 0.0);
  EXPECT_EQ(parseIioValue("17"), 17.0);
  EXPECT_EQ(parseIioValue("0.010000\n"), 0.01);
  EXPECT_EQ(parseIioValue("+3.5 \n"), 3.5);
  EXPECT_EQ(parseIioValue("-2"), -2.0);
  EXPECT_EQ(parseIioValue("1e3"), 1000.0);
  EXPECT_FALSE(parseIioValue(""));
  EXPECT_FALSE(parseIioValue("--1"));
  EXPECT_FALSE(parseIioValue("1,5"));
  EXPECT_FALSE(parseIioValue("inf"));
  EXPECT_FALSE(parseIioValue(" 1"));
}

// One sign, touching the digits; digits on both sides of a dot; digits after an exponent. The
// kernel prints "%d" or "%d.%0Nu", so anything looser is a broken driver or a torn read.
TEST(IioParse, RejectsASecondSignAndOtherNearNumbers) {
  EXPECT_FALSE(parseIioValue("+-5"));
  EXPECT_FALSE(parseIioValue("-+5"));
  EXPECT_FALSE(parseIioValue("--5"));
  EXPECT_FALSE(parseIioValue("++5"));
  EXPECT_FALSE(parseIioValue("+ 5"));
  EXPECT_FALSE(parseIioValue("5e"));
  EXPECT_FALSE(parseIioValue("5e+"));
  EXPECT_FALSE(parseIioValue("5e+-1"));
  EXPECT_FALSE(parseIioValue("5."));
  EXPECT_FALSE(parseIioValue(".5"));
  EXPECT_FALSE(parseIioValue("+"));
  EXPECT_FALSE(parseIioValue("-"));
  EXPECT_FALSE(parseIioValue("\n"));
  EXPECT_FALSE(parseIioValue("nan"));
  EXPECT_FALSE(parseIioValue("-inf"));
  EXPECT_FALSE(parseIioValue("1e999"));  // overflow
  EXPECT_FALSE(parseIioValue("1-2"));
  EXPECT_EQ(parseIioValue("-0.500000\n"), -0.5);
  EXPECT_EQ(parseIioValue("12.000000001"), 12.000000001);
  EXPECT_EQ(parseIioValue("2E-1"), 0.2);
}

TEST_F(IioLightSensorBackend, PollerPublishesLatestAndReportsFailedAndStale) {
  tree_.addDevice(0, "bh1750");
  tree_.write(0, "in_illuminance_input", "250\n");
  IioLightSensor s(cfg(), clock_);
  ASSERT_TRUE(s.open());
  LightSensorPoller p(s, clock_, 10);
  EXPECT_EQ(p.latest(clock_.now_ns(), 100).error(), Fault::kTimeout);  // nothing read yet
  p.pollOnce();
  auto r = p.latest(clock_.now_ns(), 100);
  ASSERT_TRUE(r);
  EXPECT_FLOAT_EQ(r->illuminance_lx, 250.0f);
  // Stale: the same reading seen 200 ms later is too old.
  EXPECT_EQ(p.latest(r->t_ns + 200000000, 100).error(), Fault::kTimeout);
  tree_.write(0, "in_illuminance_input", "garbage\n");
  p.pollOnce();
  EXPECT_EQ(p.latest(clock_.now_ns(), 100).error(), Fault::kProtocol);
  EXPECT_EQ(p.failures(), 1u);
  // Threaded: the poller thread picks up new values.
  tree_.write(0, "in_illuminance_input", "80\n");
  p.start();
  bool seen = false;
  for (int i = 0; i < 100 && !seen; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
    auto q = p.latest(clock_.now_ns(), 100);
    seen = q && q->illuminance_lx == 80.0f;
  }
  p.stop();
  EXPECT_TRUE(seen);
  EXPECT_GT(p.reads(), 2u);
}

}  // namespace
}  // namespace ff::hal
