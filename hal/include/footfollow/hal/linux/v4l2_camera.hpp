#pragma once
// V4l2Camera: hal::Camera over Video4Linux2 mmap streaming (UVC webcams, vivid in the kernel tests).
//   open():  open, QUERYCAP (capture + streaming), ENUM_FMT / ENUM_FRAMESIZES / ENUM_FRAMEINTERVALS,
//            S_FMT YUYV width x height, S_PARM frame rate, REQBUFS >= 4 mmap buffers, QUERYBUF + mmap.
//   start(): QBUF all, STREAMON.   acquire(): poll(timeout), DQBUF.   release(): QBUF.
//   stop():  STREAMOFF.   close(): munmap, close.
// Frame timestamps are the driver's CLOCK_MONOTONIC buffer timestamps; driver sequence numbers
// give dropped-frame counts. The injected Clock times everything else (reopen backoff, the DQBUF
// time behind stats().last_latency_ns, the fallback stamp of a driver without monotonic stamps).
// The driver's stamps are always CLOCK_MONOTONIC: with a clock other than LinuxClock (a SimClock)
// t_capture_ns and last_latency_ns mix two time bases and mean nothing; use LinuxClock with a
// real device. acquire() timeouts are poll() timeouts (real ms). ENODEV (unplug) makes acquire() fail with Fault::kIo and the camera
// then reopens itself from acquire() with exponential backoff (the reopen allocates; steady-state
// capture never does).
// Thread: one thread (the frame thread) for everything. Not deterministic (real device).
#include <array>
#include <cstdint>
#include <string>

#include "footfollow/hal/camera.hpp"
#include "footfollow/hal/clock.hpp"

namespace ff::hal {

inline constexpr int kV4l2MaxBuffers = 8;
inline constexpr int kV4l2MaxListed = 32;  // frame sizes / intervals kept from enumeration

struct V4l2CameraConfig {
  std::string device = "/dev/video0";
  int width_px = 640;
  int height_px = 480;
  int fps = 30;
  int buffers = 4;                 // 4..kV4l2MaxBuffers
  int reopen_backoff_min_ms = 100;
  int reopen_backoff_max_ms = 3200;
};

// What the device offers and what was negotiated (filled by open()).
struct V4l2Info {
  std::array<char, 32> driver{};
  std::array<char, 32> card{};
  bool has_yuyv = false;
  int n_formats = 0;
  struct Size { int w = 0, h = 0; };
  std::array<Size, kV4l2MaxListed> sizes{};  // discrete YUYV sizes (or min/max of a stepwise range)
  int n_sizes = 0;
  std::array<float, kV4l2MaxListed> fps{};   // frame rates offered at the chosen size
  int n_fps = 0;
  int width_px = 0, height_px = 0, stride_bytes = 0;
  float fps_set = 0.0f;                      // after S_PARM (driver's answer)
  int buffers = 0;
};

struct V4l2Stats {
  std::uint64_t frames = 0;
  std::uint64_t dropped = 0;        // from sequence-number gaps
  std::uint64_t sequence_anomalies = 0;  // repeated or backward sequence numbers
  std::uint64_t error_buffers = 0;  // V4L2_BUF_FLAG_ERROR
  std::uint32_t reopens = 0;
  std::uint32_t device_lost = 0;
  std::int64_t last_latency_ns = 0; // clock.now_ns() at DQBUF minus the driver timestamp
};

struct V4l2ControlSupport {
  bool exposure_auto = false, exposure_absolute = false, gain = false;
  bool autogain = false;  // V4L2_CID_AUTOGAIN: follows auto_exposure when present
};

class V4l2Camera final : public Camera {
 public:
  // The clock must outlive the camera.
  V4l2Camera(V4l2CameraConfig cfg, const Clock& clock) : cfg_(std::move(cfg)), clock_(clock) {}
  ~V4l2Camera() override;
  V4l2Camera(const V4l2Camera&) = delete;
  V4l2Camera& operator=(const V4l2Camera&) = delete;

  // kIo: cannot open; kUnsupported: not a streaming capture device, no YUYV, size refused,
  // fewer than 4 buffers; kBadArgument: config out of range.
  [[nodiscard]] Status open() override;
  [[nodiscard]] Status start() override;
  [[nodiscard]] Result<Frame> acquire(int timeout_ms) override;
  void release(const Frame& frame) override;
  void stop() override;
  void close() override;
  // Reads the controls the device has. kUnsupported if it has none of the three.
  // gain is linear relative to the control's default value (gain 1 = default).
  // exposure_ms uses V4L2_CID_EXPOSURE_ABSOLUTE (100 us units).
  [[nodiscard]] Result<ExposureSettings> exposure() const override;
  // Applies every control the device has; kUnsupported if any of the three is missing (the
  // others are still applied), kBadArgument for non-finite or negative values. In auto mode the
  // driver's auto gain (V4L2_CID_AUTOGAIN, if any) is switched on and gain is left to it; in
  // manual mode auto gain is switched off and exposure_ms and gain are written.
  [[nodiscard]] Status setExposure(const ExposureSettings& s) override;

  [[nodiscard]] const V4l2Info& info() const noexcept { return info_; }
  [[nodiscard]] const V4l2Stats& stats() const noexcept { return stats_; }
  [[nodiscard]] V4l2ControlSupport controlSupport() const noexcept { return ctl_; }

 private:
  struct Buffer { void* start = nullptr; std::size_t length = 0; bool queued = false; };
  [[nodiscard]] Status openDevice();
  [[nodiscard]] Status negotiate();
  [[nodiscard]] Status mapBuffers();
  [[nodiscard]] Status streamOn();
  void probeControls();
  void unmapAndClose();
  void markLost();
  [[nodiscard]] Status tryReopen();

  V4l2CameraConfig cfg_;
  const Clock& clock_;
  V4l2Info info_;
  V4l2Stats stats_;
  V4l2ControlSupport ctl_;
  int gain_default_ = 1, gain_min_ = 0, gain_max_ = 0;
  int exp_min_ = 1, exp_max_ = 10000;
  int fd_ = -1;
  std::array<Buffer, kV4l2MaxBuffers> bufs_{};
  int n_bufs_ = 0;
  int queued_ = 0;
  bool streaming_ = false;
  bool want_streaming_ = false;
  bool lost_ = false;
  bool have_seq_ = false;
  std::uint32_t last_seq_ = 0;
  std::int64_t next_retry_ns_ = 0;
  int backoff_ms_ = 0;
};

}  // namespace ff::hal
