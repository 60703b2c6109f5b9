#include "run.hpp"

#include <chrono>
#include <cstdio>
#include <cstring>
#include <thread>

#include "devices.hpp"
#include "footfollow/platform/config_derive.hpp"
#include "footfollow/platform/follow_stack.hpp"
#include "footfollow/platform/hw_watchdog.hpp"
#include "footfollow/platform/logger_thread.hpp"
#include "footfollow/platform/signals.hpp"

namespace ff::program {
namespace {
using platform::Config;

// The firmware is large (~6 MB of tracker state): static storage, built once.
platform::FollowStack g_stack;

void printRobot(hal::ArcosLink& link) {
  std::fprintf(stderr, "footfollow: robot '%s' connected\n", link.identity().name.data());
  // The robot's own watchdog and limits (ARCOS CONFIG): footfollow never relies on that watchdog,
  // but an operator should know what the robot will do if this program hangs.
  if (const auto& rc = link.robotConfig(); rc) {
    std::fprintf(stderr,
                 "footfollow: robot CONFIG: watchdog %u ms; trans vel max %u mm/s (top %u), accel %u / decel %u mm/s^2; "
                 "rot vel max %u deg/s (top %u), accel %u / decel %u deg/s^2; low battery %.1f V\n",
                 unsigned{rc->watchdog_ms}, unsigned{rc->trans_vel_max_mmps}, unsigned{rc->trans_vel_top_mmps},
                 unsigned{rc->trans_accel_mmps2}, unsigned{rc->trans_decel_mmps2}, unsigned{rc->rot_vel_max_degps},
                 unsigned{rc->rot_vel_top_degps}, unsigned{rc->rot_accel_degps2}, unsigned{rc->rot_decel_degps2},
                 static_cast<double>(rc->low_battery_dV) / 10.0);
  } else {
    std::fprintf(stderr, "footfollow: robot sent no CONFIG packet (its watchdog time is unknown)\n");
  }
}

// Link, camera (with the configured exposure mode), light sensor. Prints the failure.
bool openDevices(const Config& cfg, Devices& d) {
  if (auto s = d.link().open(); !s) {
    std::fprintf(stderr, "footfollow: motor link (%s) failed to open: %s\n", cfg.motor.transport.c_str(), faultName(s.error()));
    return false;
  }
  if (d.arcos() != nullptr) printRobot(*d.arcos());
  if (auto s = d.camera().open(); !s) {
    std::fprintf(stderr, "footfollow: camera (%s %s) failed to open: %s\n", cfg.camera.backend.c_str(), cfg.camera.device.c_str(),
                 faultName(s.error()));
    return false;
  }
  if (auto e = d.camera().exposure(); e) {
    hal::ExposureSettings x = *e;
    x.auto_exposure = cfg.camera.auto_exposure;
    if (auto s = d.camera().setExposure(x); !s)
      std::fprintf(stderr, "footfollow: WARNING: camera.auto_exposure = %s not applied: %s\n", cfg.camera.auto_exposure ? "true" : "false",
                   faultName(s.error()));
  }
  if (d.light() != nullptr) {
    if (auto s = d.light()->open(); !s) {
      std::fprintf(stderr, "footfollow: light sensor (%s) failed to open: %s\n", cfg.light.backend.c_str(), faultName(s.error()));
      return false;
    }
  }
  if (auto s = d.camera().start(); !s) {
    std::fprintf(stderr, "footfollow: camera failed to start: %s\n", faultName(s.error()));
    return false;
  }
  return true;
}

platform::StackThreads threadSettings(const Config& cfg) {
  platform::StackThreads t;
  t.tick.priority = cfg.rt.priority;
  t.tick.cpu = cfg.rt.cpu;
  t.tick.lock_memory = cfg.rt.lock_memory;
  t.tick.prefault_stack_bytes = static_cast<std::size_t>(cfg.rt.prefault_stack_kib) * 1024;
  t.vision.priority = cfg.rt.vision_priority;
  t.vision.cpu = cfg.rt.vision_cpu;
  t.vision.lock_memory = false;  // mlockall is process-wide: the control thread does it
  t.vision.prefault_stack_bytes = t.tick.prefault_stack_bytes;
  return t;
}

bool reportRt(const Config& cfg, const char* what, const platform::RtReport& rep) {
  if (rep.complete()) {
    std::fprintf(stderr, "footfollow: %s thread SCHED_FIFO %d%s\n", what, rep.priority, rep.memory_locked ? ", memory locked" : "");
    return true;
  }
  std::fprintf(stderr, "footfollow: WARNING: real time not fully granted to the %s thread: %s\n", what, rep.warning);
  return !cfg.rt.required;
}

// A log write error (disk full, card pulled) is printed once; the robot keeps driving: the log
// is a record, not a safety function (docs/platform.md, "Log write errors").
void reportLogFailure(const Config& cfg, const platform::LoggerThread& logger, bool& reported) {
  if (reported || !logger.failed()) return;
  reported = true;
  std::fprintf(stderr, "footfollow: WARNING: log '%s' write failed (%s): logging stopped, the robot keeps driving\n",
               cfg.log.csv_path.c_str(), std::strerror(logger.errorNumber()));
}

void superviseUntilStop(const Config& cfg, Devices& d, platform::HwWatchdog& watchdog, const platform::LoggerThread& logger) {
  using clk = std::chrono::steady_clock;
  const auto t0 = clk::now();
  auto next_report = t0 + std::chrono::milliseconds(cfg.log.perf_period_ms);
  auto next_kick = t0;
  Fault last_reason = Fault::kNone;
  bool log_failure_reported = false;
  platform::ControlLoop& loop = g_stack.control();
  while (g_stack.controlRunning()) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    const auto now = clk::now();
    reportLogFailure(cfg, logger, log_failure_reported);
    if (platform::takeRearmRequest()) {
      g_stack.step().rearm();
      loop.requestRearm();
      std::fprintf(stderr, "footfollow: re-arm requested\n");
    }
    if (const Fault r = loop.stopReason(); r != last_reason) {
      std::fprintf(stderr, "footfollow: %s%s\n", r == Fault::kNone ? "running" : "STOPPED: ", r == Fault::kNone ? "" : faultName(r));
      last_reason = r;
    }
    if (watchdog.isOpen() && now >= next_kick) {
      (void)watchdog.kickIfAlive(loop.ticks());  // a hung loop stops the kicks
      next_kick += std::chrono::milliseconds(cfg.watchdog.kick_ms);
    }
    if (now >= next_report) {
      g_stack.perf().report(stderr);
      next_report += std::chrono::milliseconds(cfg.log.perf_period_ms);
    }
    if (d.simulated() && cfg.sim.duration_s > 0 && std::chrono::duration<double>(now - t0).count() >= cfg.sim.duration_s)
      platform::requestStop();
  }
}

void printEnd(const Config& cfg) {
  g_stack.perf().report(stderr);
  std::fprintf(stderr, "footfollow: shut down after %u ticks (stop reason %s), log ring dropped %llu\n", g_stack.control().ticks(),
               faultName(g_stack.control().stopReason()), static_cast<unsigned long long>(g_stack.log().dropped()));
  if (!g_stack.runsFirmware()) return;
  const platform::FollowStep& s = g_stack.followStep();
  std::fprintf(stderr,
               "footfollow: firmware steps by state: standby=%u acquire=%u follow=%u lost=%u stopped=%u; last vision fault %s\n",
               s.steps(follow::State::kStandby), s.steps(follow::State::kAcquire), s.steps(follow::State::kFollow),
               s.steps(follow::State::kLost), s.steps(follow::State::kStopped), faultName(s.lastVisionFault()));
  (void)cfg;
}
}  // namespace

int run(const Config& cfg) {
  Devices d;
  std::string why;
  if (!d.build(cfg, &why)) {
    std::fprintf(stderr, "footfollow: %s\n", why.c_str());
    return 2;
  }
  platform::StackConfig sc;
  sc.firmware = platform::firmwareConfig(cfg);
  sc.supervisor = platform::supervisorConfig(cfg);
  sc.link_fresh_ns = platform::linkFreshness_ns(cfg);
  sc.settle_frames = cfg.camera.settle_frames;
  sc.light_period_ns = std::int64_t{cfg.light.period_ms} * 1'000'000;
  sc.acquire_timeout_ms = cfg.supervisor.frame_timeout_ns > 0 ? static_cast<int>(cfg.supervisor.frame_timeout_ns / 2'000'000) : 100;
  sc.constant_step = cfg.sim.step == "constant";
  sc.constant_v_mps = static_cast<float>(cfg.sim.constant_v_mps);
  const char* w = nullptr;
  if (auto s = g_stack.init(sc, platform::StackDevices{&d.clock(), &d.camera(), &d.link(), d.light(), &platform::stopFlag()}, &w); !s) {
    std::fprintf(stderr, "footfollow: config error: %s\n", w != nullptr ? w : faultName(s.error()));
    return 2;
  }
  if (sc.constant_step)
    std::fprintf(stderr, "footfollow: bring-up mode: driving at a constant %.2f m/s (sim.step = \"constant\")\n", cfg.sim.constant_v_mps);
  // ---- Every device, the log and the watchdog are checked before anything can enable the motors.
  if (!openDevices(cfg, d)) {
    d.link().close();
    return 1;
  }
  platform::LoggerThread logger;
  if (!cfg.log.csv_path.empty()) {
    if (auto s = logger.start(g_stack.log(), cfg.log.csv_path.c_str()); !s) {
      std::fprintf(stderr, "footfollow: cannot write log '%s': %s\n", cfg.log.csv_path.c_str(), std::strerror(logger.errorNumber()));
      d.link().close();
      return 1;
    }
  }
  platform::HwWatchdog watchdog;
  if (!cfg.watchdog.device.empty()) {
    if (auto s = watchdog.open(cfg.watchdog.device); !s) {
      std::fprintf(stderr, "footfollow: cannot open watchdog '%s'\n", cfg.watchdog.device.c_str());
      d.link().close();
      return 1;
    }
  }
  // ---- Threads: light, vision (SCHED_FIFO below the tick), control (enables the motors).
  int rc = 0;
  if (!g_stack.startThreads(threadSettings(cfg))) {
    std::fprintf(stderr, "footfollow: cannot create the vision or control thread\n");
    platform::requestStop();
    rc = 1;
  }
  const bool rt_ok = reportRt(cfg, "control", g_stack.tickReport()) & reportRt(cfg, "vision", g_stack.visionReport());
  if (!rt_ok) {
    std::fprintf(stderr, "footfollow: rt.required = true: stopping\n");
    platform::requestStop();
    rc = 3;
  } else {
    std::fprintf(stderr, "footfollow: control loop at %.0f Hz\n", cfg.rt.tick_hz);
  }
  superviseUntilStop(cfg, d, watchdog, logger);
  // ---- Clean shutdown: zero, ENABLE 0, CLOSE, close the port.
  g_stack.stopThreads();
  g_stack.control().finish();
  d.link().close();
  d.camera().stop();
  d.camera().close();
  if (d.light() != nullptr) d.light()->close();
  logger.stop();
  watchdog.close();  // magic close: a clean shutdown disarms it
  printEnd(cfg);
  return rc;
}

}  // namespace ff::program
