// Figures measured inside the kernel-in-the-loop run (qemu, Debian kernel, vivid + vcan):
// what vivid delivers (format, size, rate, dropped frames, driver-timestamp -> application
// latency) and the CAN round trip on vcan (SYNC out -> both drives' TPDO1 back, with the CiA 402
// drive fake on its own socket). Each result is printed as a "FF-FIGURE" line, which the harness
// collects. Skipped unless FF_TEST_V4L2_DEVICE / FF_TEST_VCAN are set.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <linux/videodev2.h>
#include <sys/ioctl.h>
#include <time.h>
#include <unistd.h>

#include <cstring>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "footfollow/hal/cia402/cia402_frames.hpp"
#include "footfollow/hal/linux/linux_clock.hpp"
#include "footfollow/hal/linux/socketcan_transport.hpp"
#include "footfollow/hal/linux/v4l2_camera.hpp"
#include "footfollow/hal/sim/cia402_drive_fake.hpp"
#include "latency_summary.hpp"

namespace ff::hal {
namespace {

std::int64_t nowNs(clockid_t c) { return ff::kernel_test::clockNs(c); }
using ff::kernel_test::Summary;
using ff::kernel_test::summarise;

void captureFigures(int w, int h, int fps, int frames) {
  const char* dev = std::getenv("FF_TEST_V4L2_DEVICE");
  if (dev == nullptr) GTEST_SKIP() << "FF_TEST_V4L2_DEVICE not set";
  V4l2CameraConfig c;
  c.device = dev;
  c.width_px = w;
  c.height_px = h;
  c.fps = fps;
  LinuxClock clock;
  V4l2Camera cam(c, clock);
  ASSERT_TRUE(cam.open());
  const V4l2Info& info = cam.info();
  std::printf("FF-FIGURE vivid driver=%s card=\"%s\" formats=%d yuyv=%d sizes=", info.driver.data(), info.card.data(),
              info.n_formats, info.has_yuyv ? 1 : 0);
  for (int i = 0; i < info.n_sizes; ++i) std::printf("%s%dx%d", i ? "," : "", info.sizes[i].w, info.sizes[i].h);
  std::printf(" fps_offered@%dx%d=", w, h);
  for (int i = 0; i < info.n_fps; ++i) std::printf("%s%.2f", i ? "," : "", static_cast<double>(info.fps[i]));
  std::printf("\n");
  const auto ctl = cam.controlSupport();
  std::printf("FF-FIGURE vivid controls exposure_auto=%d exposure_absolute=%d gain=%d\n", ctl.exposure_auto,
              ctl.exposure_absolute, ctl.gain);
  ASSERT_TRUE(cam.start());
  std::vector<double> lat_ms;
  std::int64_t t_first = 0, t_last = 0;
  std::uint32_t seq_first = 0, seq_last = 0;
  int got = 0, timeouts = 0;
  while (got < frames && timeouts < 20) {
    auto f = cam.acquire(1000);
    if (!f) {
      ++timeouts;
      continue;
    }
    const std::int64_t now = nowNs(CLOCK_MONOTONIC);
    if (got == 0) {
      t_first = f->t_capture_ns;
      seq_first = f->sequence;
    }
    t_last = f->t_capture_ns;
    seq_last = f->sequence;
    lat_ms.push_back(static_cast<double>(now - f->t_capture_ns) * 1e-6);
    cam.release(*f);
    ++got;
  }
  const V4l2Stats st = cam.stats();
  cam.close();
  ASSERT_GE(got, frames / 2) << "vivid delivered too few frames";
  const double span_s = static_cast<double>(t_last - t_first) * 1e-9;
  const double rate = span_s > 0 ? static_cast<double>(got - 1) / span_s : 0.0;
  const double seq_rate = span_s > 0 ? static_cast<double>(seq_last - seq_first) / span_s : 0.0;
  const Summary l = summarise(lat_ms);
  std::printf(
      "FF-FIGURE vivid YUYV %dx%d stride=%d requested_fps=%d s_parm_fps=%.2f buffers=%d frames=%d "
      "delivered_fps=%.2f driver_seq_fps=%.2f dropped=%llu seq_anomalies=%llu error_buffers=%llu timeouts=%d "
      "latency_ms(driver ts->app) min=%.3f median=%.3f p99=%.3f max=%.3f\n",
      w, h, info.stride_bytes, fps, static_cast<double>(info.fps_set), info.buffers, got, rate, seq_rate,
      static_cast<unsigned long long>(st.dropped), static_cast<unsigned long long>(st.sequence_anomalies),
      static_cast<unsigned long long>(st.error_buffers), timeouts, l.min,
      l.median, l.p99, l.max);
  // vivid computes its stamps on an ideal frame grid (stream start + sequence x period) and, with
  // the default "End of Frame" source, adds 90% of a period ("media: vivid: Improve timestamping",
  // linux-media 2018): the stamp is ahead of delivery, so the raw "latency" is negative.
  // Adding 0.9 period gives the delay from the frame's start-of-frame grid time to the app.
  // What must hold: the stamps are CLOCK_MONOTONIC (a REALTIME stamp would be decades off).
  const double period_ms = 1000.0 / fps;
  std::printf("FF-FIGURE vivid %dx%d latency grid start-of-frame->app (raw + 0.9 period): median=%.3f ms p99=%.3f ms max=%.3f ms\n",
              w, h, l.median + 0.9 * period_ms, l.p99 + 0.9 * period_ms, l.max + 0.9 * period_ms);
  EXPECT_GT(l.min, -2.0 * period_ms) << "driver timestamps are not on CLOCK_MONOTONIC";
  EXPECT_LT(l.max, 500.0) << "driver timestamps are not on CLOCK_MONOTONIC";
  // Under TCG on a loaded host the guest occasionally misses a frame; that is a measurement, not
  // a failure, as long as capture keeps up (at most 10% dropped).
  EXPECT_LE(st.dropped, static_cast<std::uint64_t>(frames / 10));
  EXPECT_LE(st.sequence_anomalies, static_cast<std::uint64_t>(frames / 10));
}

TEST(KernelFigures, Vivid640x480At25) { captureFigures(640, 480, 25, 75); }
TEST(KernelFigures, Vivid640x360At30) { captureFigures(640, 360, 30, 90); }

// vivid's "Disconnect" button control emulates a USB unplug: ioctls then fail (ENODEV / EIO) and
// the node comes back once every file handle is closed. The camera must report kIo, drop its
// handle, and reopen by itself with backoff.
bool pressVividDisconnect(const char* dev) {
  const int fd = ::open(dev, O_RDWR | O_NONBLOCK);
  if (fd < 0) return false;
  bool pressed = false;
  v4l2_queryctrl q{};
  q.id = V4L2_CTRL_FLAG_NEXT_CTRL;
  while (::ioctl(fd, VIDIOC_QUERYCTRL, &q) == 0) {
    if (q.type == V4L2_CTRL_TYPE_BUTTON && std::strcmp(reinterpret_cast<const char*>(q.name), "Disconnect") == 0) {
      v4l2_control c{};
      c.id = q.id;
      c.value = 1;
      pressed = ::ioctl(fd, VIDIOC_S_CTRL, &c) == 0;
      break;
    }
    q.id |= V4L2_CTRL_FLAG_NEXT_CTRL;
  }
  ::close(fd);
  return pressed;
}

TEST(KernelFigures, VividUnplugIsReportedAndReopenedWithBackoff) {
  const char* dev = std::getenv("FF_TEST_V4L2_DEVICE");
  if (dev == nullptr) GTEST_SKIP() << "FF_TEST_V4L2_DEVICE not set";
  V4l2CameraConfig c;
  c.device = dev;
  c.width_px = 640;
  c.height_px = 360;
  c.fps = 30;
  c.reopen_backoff_min_ms = 50;
  LinuxClock clock;
  V4l2Camera cam(c, clock);
  ASSERT_TRUE(cam.open());
  ASSERT_TRUE(cam.start());
  for (int i = 0; i < 3; ++i) {
    auto f = cam.acquire(1000);
    ASSERT_TRUE(f);
    cam.release(*f);
  }
  ASSERT_TRUE(pressVividDisconnect(dev)) << "vivid has no Disconnect control";
  const std::int64_t t_unplug = nowNs(CLOCK_MONOTONIC);
  Fault first = Fault::kNone;
  std::int64_t t_back = 0;
  int io_errors = 0;
  while (nowNs(CLOCK_MONOTONIC) - t_unplug < 5000000000LL) {
    auto f = cam.acquire(100);
    if (f) {
      if (cam.stats().reopens > 0) {
        t_back = nowNs(CLOCK_MONOTONIC);
        cam.release(*f);
        break;
      }
      cam.release(*f);  // a frame already queued before the unplug
      continue;
    }
    if (first == Fault::kNone && f.error() != Fault::kTimeout) first = f.error();
    if (f.error() == Fault::kIo) ++io_errors;
    ::usleep(10000);
  }
  const V4l2Stats st = cam.stats();
  std::printf("FF-FIGURE vivid unplug: first fault=%s io_errors=%d device_lost=%u reopens=%u back_after_ms=%.1f\n",
              faultName(first), io_errors, st.device_lost, st.reopens,
              t_back ? static_cast<double>(t_back - t_unplug) * 1e-6 : -1.0);
  EXPECT_EQ(first, Fault::kIo);
  EXPECT_EQ(st.device_lost, 1u);
  EXPECT_GE(st.reopens, 1u);
  EXPECT_NE(t_back, 0) << "frames did not come back after the reopen";
  cam.close();
}

TEST(KernelFigures, VcanSyncToTpdoRoundTrip) {
  const char* ifname = std::getenv("FF_TEST_VCAN");
  if (ifname == nullptr) GTEST_SKIP() << "FF_TEST_VCAN not set";
  const CanFilter filters[] = {{0x180, 0x780}};
  auto master = FdCanTransport::openRaw(ifname, filters);
  auto drive = FdCanTransport::openRaw(ifname, {});
  ASSERT_TRUE(master && drive);
  LinuxClock clock;
  sim::Cia402DriveFake fake(*drive, clock, {});
  fake.start();
  ASSERT_TRUE(master->send(cia402::encodeNmt(cia402::NmtCommand::kStart, 0)));
  std::vector<double> rtt_us, kernel_to_app_us;
  int lost = 0;
  for (int i = 0; i < 400; ++i) {
    const std::int64_t t0 = nowNs(CLOCK_MONOTONIC);
    ASSERT_TRUE(master->send(cia402::encodeSync()));
    int seen = 0;
    while (seen < 2) {
      auto rx = master->receive(100);
      if (!rx) {
        ++lost;
        break;
      }
      const std::int64_t t_app_real = nowNs(CLOCK_REALTIME);
      if (cia402::classify(rx->frame).kind != cia402::FrameKind::kTpdo1) continue;
      if (rx->t_kernel_ns != 0) kernel_to_app_us.push_back(static_cast<double>(t_app_real - rx->t_kernel_ns) * 1e-3);
      ++seen;
    }
    if (seen == 2 && i >= 10) rtt_us.push_back(static_cast<double>(nowNs(CLOCK_MONOTONIC) - t0) * 1e-3);  // skip warm-up
  }
  fake.stop();
  const Summary r = summarise(rtt_us), k = summarise(kernel_to_app_us);
  std::printf(
      "FF-FIGURE vcan SYNC->2xTPDO1 round trip (drive fake thread on its own raw socket) n=%zu lost=%d "
      "rtt_us min=%.1f median=%.1f p99=%.1f max=%.1f; kernel rx timestamp->app us median=%.1f p99=%.1f\n",
      rtt_us.size(), lost, r.min, r.median, r.p99, r.max, k.median, k.p99);
  EXPECT_GT(rtt_us.size(), 300u);
  EXPECT_EQ(lost, 0);
}

}  // namespace
}  // namespace ff::hal
