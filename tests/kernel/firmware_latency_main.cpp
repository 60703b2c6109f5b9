// Kernel-in-the-loop figure: latency from vivid's driver timestamp to the firmware output.
// Opens FF_TEST_V4L2_DEVICE (vivid) through hal::V4l2Camera at 640x480 YUYV 25 fps, runs
// ff::follow::FirmwareStep (default config, armed on frame 1, healthy base) on every
// frame, and for each frame (after kWarmupFrames) records
//   output latency = CLOCK_MONOTONIC right after step() returns - Frame::t_capture_ns (driver ts)
//   step time      = CLOCK_MONOTONIC after step() - CLOCK_MONOTONIC before step()
// printed as FF-FIGURE lines. Dynamically linked (the firmware needs libhwy.so): the harness
// copies its shared libraries and the loader into the initramfs.
// Timing numbers are reported, never judged; exit 1 only on functional errors (init/open/start
// failed, too few frames, any vision fault, a non-finite command, never leaving STOPPED).
// Without FF_TEST_V4L2_DEVICE it prints SKIP and exits 0 (host runs).
#include <time.h>

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <vector>

#include "footfollow/follow/firmware_step.hpp"
#include "footfollow/hal/linux/linux_clock.hpp"
#include "footfollow/hal/linux/v4l2_camera.hpp"
#include "hwy/targets.h"
#include "latency_summary.hpp"

namespace {

constexpr int kWidthPx = 640;
constexpr int kHeightPx = 480;
constexpr int kFps = 25;
constexpr int kFrames = 75;
constexpr int kWarmupFrames = 3;  // first frames pay page faults of the tracker's buffers
constexpr int kMaxTimeouts = 20;

std::int64_t monoNs() { return ff::kernel_test::clockNs(CLOCK_MONOTONIC); }
using ff::kernel_test::Summary;
using ff::kernel_test::summarise;

// ~6 MB: static storage, as firmware_step.hpp asks.
ff::follow::FirmwareStep g_fw;

}  // namespace

int main() {
  const char* dev = std::getenv("FF_TEST_V4L2_DEVICE");
  if (dev == nullptr || *dev == 0) {
    std::printf("SKIP firmware_latency: FF_TEST_V4L2_DEVICE not set\n");
    return 0;
  }
  if (const ff::Status s = g_fw.init(ff::follow::FirmwareConfig{}); !s) {
    std::printf("FAIL firmware_latency: FirmwareStep::init: %s\n", ff::faultName(s.error()));
    return 1;
  }
  ff::hal::V4l2CameraConfig c;
  c.device = dev;
  c.width_px = kWidthPx;
  c.height_px = kHeightPx;
  c.fps = kFps;
  ff::hal::LinuxClock clock;
  ff::hal::V4l2Camera cam(c, clock);
  if (const ff::Status s = cam.open(); !s) {
    std::printf("FAIL firmware_latency: open %s: %s\n", dev, ff::faultName(s.error()));
    return 1;
  }
  if (const ff::Status s = cam.start(); !s) {
    std::printf("FAIL firmware_latency: start: %s\n", ff::faultName(s.error()));
    return 1;
  }

  ff::follow::BaseInputs base;
  base.link_ok = true;
  base.battery_V = 12.5f;
  ff::follow::OperatorInputs op;
  std::vector<double> out_ms, step_ms, app_ms;
  std::vector<double> step_learn_ms, step_acquire_ms;  // by what the vision side ran
  std::vector<double> out_acquire_ms;                 // output latency of the acquisition frames
  int acquire_status_n[5] = {};   // per ff::track::AcquireStatus, acquisition frames
  double freeze_step_ms = -1.0;   // the step on which the background model completed (froze)
  out_ms.reserve(kFrames);
  step_ms.reserve(kFrames);
  app_ms.reserve(kFrames);
  int got = 0, timeouts = 0, bad = 0;
  int vision_faults = 0;
  ff::follow::State last_state = ff::follow::State::kStopped;
  while (got < kFrames + kWarmupFrames && timeouts < kMaxTimeouts) {
    auto f = cam.acquire(1000);
    if (!f) {
      ++timeouts;
      continue;
    }
    const std::int64_t t_app = monoNs();
    const bool learning = !g_fw.tracker().backgroundReady();
    op.arm = got >= 1 && got < 3;  // rising edge on frame 1: STOPPED -> STANDBY (learn, then acquire)
    const ff::follow::FirmwareOutput o = g_fw.step(f->image, f->t_capture_ns, base, op);
    const std::int64_t t_out = monoNs();
    cam.release(*f);
    if (!o.cmd.isFinite()) ++bad;
    // Acquisition failing to find feet in vivid's test pattern is expected; other faults are not.
    if (o.vision_fault != ff::Fault::kNone) ++vision_faults;
    last_state = o.record.state;
    if (got >= kWarmupFrames) {
      out_ms.push_back(static_cast<double>(t_out - f->t_capture_ns) * 1e-6);
      app_ms.push_back(static_cast<double>(t_app - f->t_capture_ns) * 1e-6);
      step_ms.push_back(static_cast<double>(t_out - t_app) * 1e-6);
      if (learning && g_fw.tracker().backgroundReady()) freeze_step_ms = step_ms.back();
      if (last_state == ff::follow::State::kStandby) {
        (learning ? step_learn_ms : step_acquire_ms).push_back(step_ms.back());
        if (!learning) {
          out_acquire_ms.push_back(out_ms.back());
          const auto k = static_cast<unsigned>(o.acquire_status);
          if (k < 5) ++acquire_status_n[k];
        }
      }
    }
    ++got;
  }
  const ff::hal::V4l2Stats st = cam.stats();
  cam.stop();
  cam.close();

  const Summary o = summarise(out_ms);
  const Summary a = summarise(app_ms);
  const Summary s = summarise(step_ms);
  const Summary sl = summarise(step_learn_ms);
  const Summary sa = summarise(step_acquire_ms);
  const Summary oa = summarise(out_acquire_ms);
  const std::vector<std::int64_t> targets = hwy::SupportedAndGeneratedTargets();
  const double period_ms = 1000.0 / cam.info().fps_set;
  std::printf(
      "FF-FIGURE firmware vivid YUYV %dx%d s_parm_fps=%.2f frames=%zu (after %d warm-up) dropped=%llu timeouts=%d "
      "final_state=%s vision_faults=%d\n",
      kWidthPx, kHeightPx, static_cast<double>(cam.info().fps_set), out_ms.size(), kWarmupFrames,
      static_cast<unsigned long long>(st.dropped), timeouts, ff::follow::stateName(last_state), vision_faults);
  std::printf("FF-FIGURE firmware acquisition results on vivid's pattern:");
  for (unsigned k = 0; k < 5; ++k) {
    std::printf(" %s=%d", ff::track::acquireStatusName(static_cast<ff::track::AcquireStatus>(k)), acquire_status_n[k]);
  }
  std::printf("\n");
  std::printf(
      "FF-FIGURE firmware step time (FirmwareStep::step alone, hwy target %s) min=%.3f median=%.3f p99=%.3f max=%.3f ms; "
      "learning background n=%zu median=%.3f max=%.3f ms (of which the freezing step %.3f ms); acquisition n=%zu median=%.3f max=%.3f ms\n",
      targets.empty() ? "?" : hwy::TargetName(targets.front()), s.min, s.median, s.p99, s.max, step_learn_ms.size(),
      sl.median, sl.max, freeze_step_ms, step_acquire_ms.size(), sa.median, sa.max);
  std::printf(
      "FF-FIGURE firmware latency_ms(driver ts->firmware output) raw min=%.3f median=%.3f p99=%.3f max=%.3f "
      "(driver ts->app, same frames: median=%.3f p99=%.3f)\n",
      o.min, o.median, o.p99, o.max, a.median, a.p99);
  // vivid's stamps are computed on an ideal grid and, with the default "End of Frame" source,
  // lie 0.9 period after the frame's grid start (docs/kernel-tests.md): add 0.9 period back.
  std::printf(
      "FF-FIGURE firmware latency_ms grid start-of-frame->firmware output (raw + 0.9 period = +%.1f ms) "
      "min=%.3f median=%.3f p99=%.3f max=%.3f\n",
      0.9 * period_ms, o.min + 0.9 * period_ms, o.median + 0.9 * period_ms, o.p99 + 0.9 * period_ms,
      o.max + 0.9 * period_ms);
  std::printf(
      "FF-FIGURE firmware latency_ms grid start-of-frame->firmware output, steady state (acquisition frames, n=%zu) "
      "min=%.3f median=%.3f p99=%.3f max=%.3f\n",
      out_acquire_ms.size(), oa.min + 0.9 * period_ms, oa.median + 0.9 * period_ms, oa.p99 + 0.9 * period_ms,
      oa.max + 0.9 * period_ms);

  int rc = 0;
  if (got < kFrames / 2 + kWarmupFrames) {
    std::printf("FAIL firmware_latency: only %d frames from %s\n", got, dev);
    rc = 1;
  }
  if (bad > 0) {
    std::printf("FAIL firmware_latency: %d non-finite wheel commands\n", bad);
    rc = 1;
  }
  if (vision_faults > 0) {
    std::printf("FAIL firmware_latency: %d steps reported a vision fault\n", vision_faults);
    rc = 1;
  }
  if (last_state == ff::follow::State::kStopped) {
    std::printf("FAIL firmware_latency: the firmware never left STOPPED after arm\n");
    rc = 1;
  }
  std::printf("%s firmware_latency\n", rc == 0 ? "PASS" : "FAIL");
  return rc;
}
