// Config: defaults, the example files, layers, --set, and errors that name the key and the range.
#include <gtest/gtest.h>

#include <string>

#include "footfollow/platform/config.hpp"
#include "footfollow/platform/config_derive.hpp"

namespace ff::platform {
namespace {

std::string errorOf(std::string_view text) {
  auto r = parseConfig(text, "t.toml");
  EXPECT_FALSE(r.has_value()) << text;
  return r ? std::string() : r.error().message;
}
std::string keyOf(std::string_view text) {
  auto r = parseConfig(text, "t.toml");
  EXPECT_FALSE(r.has_value()) << text;
  return r ? std::string() : r.error().key;
}

// The repository root (a compile definition of the test build).
std::string sourceDir() { return FF_SOURCE_DIR; }

TEST(Config, EmptyFileGivesTheStructDefaults) {
  auto r = parseConfig("", "t.toml");
  ASSERT_TRUE(r.has_value()) << r.error().message;
  const follow::FirmwareConfig fw{};
  EXPECT_EQ(r->camera.width_px, 640);
  EXPECT_DOUBLE_EQ(r->camera.fps, 30.0);
  EXPECT_DOUBLE_EQ(r->firmware.loop.camera.intrinsics.f_px, fw.loop.camera.intrinsics.f_px);
  EXPECT_DOUBLE_EQ(r->firmware.loop.camera.mount.tilt_rad, fw.loop.camera.mount.tilt_rad);
  EXPECT_DOUBLE_EQ(r->firmware.loop.ibvs.lambda_v, 0.6);
  EXPECT_DOUBLE_EQ(r->firmware.loop.limits.v_max_mps, 1.2);
  EXPECT_DOUBLE_EQ(r->firmware.loop.limits.d_stop_m, 0.6);
  EXPECT_DOUBLE_EQ(r->firmware.loop.limits.brake_decel_mps2, r->firmware.loop.limits.a_max_mps2);
  EXPECT_EQ(r->firmware.loop.machine.lost_after_ns, 500'000'000);
  EXPECT_EQ(r->firmware.tracker.particles_per_foot, 1200);
  EXPECT_EQ(r->supervisor.step_budget_ns, 40'000'000);
  EXPECT_EQ(r->rt.vision_priority, 70);
  EXPECT_EQ(r->motor.tcp_port, 8101);
  EXPECT_FALSE(r->sim.enabled);
}

TEST(Config, ValuesAreReadInTheUsersUnits) {
  auto r = parseConfig(R"(
[camera]
width_px = 320
height_px = 240
cx_px = 160
cy_px = 120
backend = "sim"
[mount]
tilt_deg = 30
[follow]
lost_timeout_ms = 750
[tracker]
feature = "rgb"
exclusion = 0.5
noise.jump_fraction = 0.2
[tracker.background]
frames = 4
[supervisor]
tick_tolerance_us = 3000
[motor]
transport = "can"
baud = 115200
[can]
left_node = 5
right_node = 6
[limits]
v_max_mps = 1  # an integer is fine for a number
)", "t.toml");
  ASSERT_TRUE(r.has_value()) << r.error().message;
  EXPECT_EQ(r->camera.width_px, 320);
  EXPECT_EQ(r->camera.backend, "sim");
  EXPECT_DOUBLE_EQ(r->firmware.loop.camera.intrinsics.cx_px, 160.0);
  EXPECT_NEAR(r->firmware.loop.camera.mount.tilt_rad, camera::degToRad(30.0), 1e-15);
  EXPECT_EQ(r->firmware.loop.machine.lost_after_ns, 750'000'000);
  EXPECT_EQ(r->firmware.tracker.method, track::Method::kRgb);
  EXPECT_FLOAT_EQ(r->firmware.tracker.exclusion, 0.5f);
  EXPECT_FLOAT_EQ(r->firmware.tracker.noise.jump_fraction, 0.2f);
  EXPECT_EQ(r->firmware.tracker.background.frames, 4);
  EXPECT_EQ(r->supervisor.tick_tolerance_ns, 3'000'000);
  EXPECT_EQ(r->motor.transport, "can");
  EXPECT_EQ(r->motor.baud, 115200);
  EXPECT_EQ(r->can.link.left_node, 5);
  EXPECT_DOUBLE_EQ(r->firmware.loop.limits.v_max_mps, 1.0);
}

TEST(Config, RangeErrorsNameTheKeyAndTheRange) {
  EXPECT_EQ(errorOf("[camera]\nwidth_px = 9999\n"),
            "t.toml:2: 'camera.width_px' must be integer in [64, 640] px (got 9999)");
  EXPECT_EQ(errorOf("[rt]\npriority = 0\n"), "t.toml:2: 'rt.priority' must be integer in [2, 99] (got 0)");
  EXPECT_EQ(errorOf("[limits]\nv_max_mps = 3.5\n"),
            "t.toml:2: 'limits.v_max_mps' must be number in [0.05, 1.5] m/s (got 3.5)");
  EXPECT_EQ(errorOf("[control]\nlambda_v = nan\n"),
            "t.toml:2: 'control.lambda_v' must be number in [0.01, 10] 1/s (got nan)");
  EXPECT_EQ(errorOf("[motor]\nbaud = 4800\n"),
            "t.toml:2: 'motor.baud' must be one of 9600|19200|38400|57600|115200 baud (got 4800)");
  EXPECT_EQ(errorOf("[motor]\ntransport = \"usb\"\n"),
            "t.toml:2: 'motor.transport' must be one of serial|tcp|can|sim (got \"usb\")");
  EXPECT_EQ(errorOf("[tracker]\nfeature = \"hsv\"\n"), "t.toml:2: 'tracker.feature' must be one of hprime|rgb (got \"hsv\")");
  EXPECT_EQ(errorOf("[supervisor]\nframe_timeout_ms = 5\n"),
            "t.toml:2: 'supervisor.frame_timeout_ms' must be integer in [20, 2000] ms (got 5)");
}

// Values the firmware rejects are rejected by the loader, naming the key (not "bad_argument").
TEST(Config, FirmwareRejectsAreLoaderErrors) {
  EXPECT_EQ(keyOf("[mount]\ntilt_deg = 0\n"), "mount.tilt_deg");
  EXPECT_NE(errorOf("[mount]\ntilt_deg = 0\n").find("number in [5, 80] deg"), std::string::npos);
  EXPECT_EQ(keyOf("[control]\nlambda_v = 0\n"), "control.lambda_v");
  EXPECT_EQ(keyOf("[limits]\nv_max_mps = 0\n"), "limits.v_max_mps");
  EXPECT_EQ(keyOf("[tracker]\nparticles_per_foot = 0\n"), "tracker.particles_per_foot");
  EXPECT_EQ(keyOf("[follow]\nacquire_frames = 0\n"), "follow.acquire_frames");
}

TEST(Config, TypeErrorsNameTheKey) {
  EXPECT_NE(errorOf("[camera]\nwidth_px = \"wide\"\n").find("'camera.width_px' must be integer in [64, 640] px (got a string)"),
            std::string::npos);
  EXPECT_NE(errorOf("[camera]\nwidth_px = 320.5\n").find("'camera.width_px' must be integer"), std::string::npos);
  EXPECT_NE(errorOf("[rt]\nlock_memory = 1\n").find("'rt.lock_memory' must be true or false"), std::string::npos);
  EXPECT_NE(errorOf("[tracker]\nfeature = 1\n").find("'tracker.feature' must be one of hprime|rgb"), std::string::npos);
}

TEST(Config, UnknownKeysAreErrors) {
  EXPECT_EQ(errorOf("[camera]\nwidht_px = 320\n"), "t.toml:2: unknown key 'camera.widht_px'");
  EXPECT_EQ(errorOf("[gains]\nlambda_v = 1\n"), "t.toml:1: unknown section [gains]");
  EXPECT_NE(errorOf("tick_hz = 50\n").find("unknown key 'tick_hz'"), std::string::npos);
  EXPECT_NE(errorOf("[sim]\nframes = 450\n").find("unknown key 'sim.frames'"), std::string::npos);
  EXPECT_NE(errorOf("[tracker.noise]\npos = 1\n").find("unknown key 'tracker.noise.pos'"), std::string::npos);
}

TEST(Config, CrossChecks) {
  EXPECT_EQ(keyOf("[camera]\nwidth_px = 300\n"), "camera.cx_px");
  EXPECT_NE(errorOf("[camera]\nwidth_px = 300\n").find("'camera.cx_px' must be < camera.width_px (300"), std::string::npos);
  EXPECT_EQ(keyOf("[camera]\nheight_px = 200\n"), "camera.cy_px");
  EXPECT_EQ(keyOf("[camera]\nwidth_px = 321\ncx_px = 100\n"), "camera.width_px");
  EXPECT_EQ(keyOf("[rt]\ntick_hz = 500\n[supervisor]\ntick_tolerance_us = 5000\n"), "supervisor.tick_tolerance_us");
  EXPECT_EQ(keyOf("[rt]\nvision_priority = 80\n"), "rt.vision_priority");
  EXPECT_EQ(keyOf("[limits]\nd_stop_m = 1.0\n"), "limits.d_resume_m");
  EXPECT_TRUE(parseConfig("[limits]\nd_stop_m = 1.0\nd_resume_m = 1.1\n", "t.toml").has_value());
  EXPECT_EQ(keyOf("[light]\nbackend = \"none\"\n"), "light.backend");
  EXPECT_TRUE(parseConfig("[light]\nbackend = \"none\"\n[supervisor]\nlight_required = false\n", "t.toml").has_value());
  EXPECT_EQ(keyOf("[can]\nright_node = 1\n"), "can.right_node");
  EXPECT_EQ(keyOf("[tracker]\nacc_bin_px = 1\nacc_sigma_px = 40\n"), "tracker.acc_sigma_px");
  EXPECT_EQ(keyOf("[tracker.background]\nshadow_min_ratio = 0.9\nshadow_max_ratio = 0.5\n"),
            "tracker.background.shadow_max_ratio");
  // The IBVS target must be below the horizon guard: a shallow tilt with a short lens is not.
  EXPECT_EQ(keyOf("[camera]\nf_px = 100\n[mount]\ntilt_deg = 5\n"), "mount.tilt_deg");
}

TEST(Config, SyntaxErrorsHaveALine) {
  const std::string e = errorOf("[camera]\nwidth_px = = 3\n");
  EXPECT_NE(e.find("t.toml:2: TOML syntax error"), std::string::npos) << e;
}

TEST(Config, MissingFile) {
  auto r = loadConfig("/nonexistent/robot.toml");
  ASSERT_FALSE(r.has_value());
  EXPECT_NE(r.error().message.find("cannot open"), std::string::npos);
}

TEST(Config, ExampleFilesLoad) {
  const std::string dir = sourceDir() + "/platform/config/";
  for (const char* f : {"robot.toml", "sim-robot.toml"}) {
    auto r = loadConfig(dir + f);
    EXPECT_TRUE(r.has_value()) << f << ": " << (r ? "" : r.error().message);
  }
  auto sim = loadConfig(dir + "sim-robot.toml");
  ASSERT_TRUE(sim.has_value());
  EXPECT_TRUE(sim->sim.enabled);
}

// robot.toml then sim-robot.toml: the later file wins key by key, the rest is the robot's.
TEST(Config, LayersOverrideKeyByKey) {
  const std::string dir = sourceDir() + "/platform/config/";
  auto robot = loadConfig(dir + "robot.toml");
  auto sim = loadConfigLayers({dir + "robot.toml", dir + "sim-robot.toml"});
  ASSERT_TRUE(robot.has_value()) << robot.error().message;
  ASSERT_TRUE(sim.has_value()) << sim.error().message;
  EXPECT_EQ(robot->camera.backend, "v4l2");
  EXPECT_EQ(sim->camera.backend, "sim");
  EXPECT_EQ(sim->motor.transport, "sim");
  EXPECT_EQ(sim->light.backend, "sim");
  EXPECT_FALSE(sim->rt.required);
  EXPECT_TRUE(sim->sim.enabled);
  EXPECT_EQ(sim->rt.priority, robot->rt.priority);
  EXPECT_DOUBLE_EQ(sim->firmware.loop.camera.mount.tilt_rad, robot->firmware.loop.camera.mount.tilt_rad);
  EXPECT_EQ(sim->motor.serial_path, robot->motor.serial_path);
  // A relation broken only by the combination is still found, naming both files.
  auto missing = loadConfigLayers({dir + "robot.toml", "/nonexistent/x.toml"});
  ASSERT_FALSE(missing.has_value());
  EXPECT_NE(missing.error().message.find("/nonexistent/x.toml: cannot open"), std::string::npos);
}

TEST(Config, ApplySettingUsesTheLoadersChecks) {
  Config c;
  ASSERT_TRUE(applySetting(c, "tracker.exclusion=0.5").has_value());
  EXPECT_FLOAT_EQ(c.firmware.tracker.exclusion, 0.5f);
  ASSERT_TRUE(applySetting(c, "tracker.feature=rgb").has_value());
  EXPECT_EQ(c.firmware.tracker.method, track::Method::kRgb);
  ASSERT_TRUE(applySetting(c, "camera.backend=\"sim\"").has_value());
  EXPECT_EQ(c.camera.backend, "sim");
  ASSERT_TRUE(applySetting(c, "mount.tilt_deg=25").has_value());
  EXPECT_NEAR(c.firmware.loop.camera.mount.tilt_rad, camera::degToRad(25.0), 1e-15);
  ASSERT_TRUE(applySetting(c, "limits.allow_reverse=true").has_value());
  EXPECT_TRUE(c.firmware.loop.limits.allow_reverse);

  auto e = applySetting(c, "limits.v_max_mps=0");
  ASSERT_FALSE(e.has_value());
  EXPECT_EQ(e.error().message, "--set: 'limits.v_max_mps' must be number in [0.05, 1.5] m/s (got 0)");
  EXPECT_DOUBLE_EQ(c.firmware.loop.limits.v_max_mps, 1.2) << "unchanged on an error";
  EXPECT_EQ(applySetting(c, "tracker.feature=hsv").error().key, "tracker.feature");
  EXPECT_NE(applySetting(c, "tracker.nope=1").error().message.find("unknown key 'tracker.nope'"), std::string::npos);
  EXPECT_NE(applySetting(c, "tracker.exclusion").error().message.find("KEY=VALUE"), std::string::npos);
  EXPECT_NE(applySetting(c, "camera.width_px=wide").error().message.find("(got a string)"), std::string::npos);
  EXPECT_TRUE(checkConfig(c).has_value());
}

TEST(Config, Derived) {
  auto r = parseConfig(R"(
[rt]
tick_hz = 100
[supervisor]
status_timeout_ms = 250
[limits]
a_max_mps2 = 0.4
brake_decel_mps2 = 0.3
v_max_mps = 0.8
)", "t.toml");
  ASSERT_TRUE(r.has_value()) << r.error().message;
  EXPECT_EQ(supervisorConfig(*r).tick_period_ns, 10'000'000);
  EXPECT_EQ(supervisorConfig(*r).status_timeout_ns, 250'000'000);
  EXPECT_EQ(linkFreshness_ns(*r), 250'000'000);
  const hal::ArcosLinkConfig a = arcosLinkConfig(*r);
  EXPECT_EQ(a.set_accel_mmps2, 400);
  EXPECT_EQ(a.set_decel_mmps2, 300);
  EXPECT_EQ(a.sip_timeout_ms, 250 + kSipTimeoutMargin_ms);
  EXPECT_FLOAT_EQ(a.max_v_mps, 0.8f);
  EXPECT_DOUBLE_EQ(firmwareConfig(*r).loop.limits.v_max_mps, 0.8);
  EXPECT_EQ(cia402LinkConfig(*r).right_node, 2);
}

}  // namespace
}  // namespace ff::platform
