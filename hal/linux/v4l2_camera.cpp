// V4L2 mmap-streaming camera (see header).
#include "footfollow/hal/linux/v4l2_camera.hpp"

#include <fcntl.h>
#include <linux/videodev2.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <sys/mman.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace ff::hal {
namespace {

int xioctl(int fd, unsigned long req, void* arg) {
  int r;
  do {
    r = ::ioctl(fd, req, arg);
  } while (r < 0 && errno == EINTR);
  return r;
}

bool finiteF(float x) { return x == x && x - x == 0.0f; }

template <std::size_t N>
void copyName(std::array<char, 32>& dst, const std::uint8_t (&src)[N]) {
  const std::size_t n = N < dst.size() - 1 ? N : dst.size() - 1;
  std::memcpy(dst.data(), src, n);
  dst[n] = '\0';
}

}  // namespace

V4l2Camera::~V4l2Camera() { close(); }

Status V4l2Camera::open() {
  if (cfg_.width_px <= 0 || cfg_.height_px <= 0 || cfg_.width_px % 2 != 0 || cfg_.width_px > 4096 ||
      cfg_.height_px > 4096 || cfg_.fps <= 0 || cfg_.fps > 240 || cfg_.buffers < 4 || cfg_.buffers > kV4l2MaxBuffers)
    return fail(Fault::kBadArgument);
  if (fd_ >= 0) close();
  stats_ = V4l2Stats{};
  lost_ = false;
  want_streaming_ = false;
  backoff_ms_ = cfg_.reopen_backoff_min_ms;
  return openDevice();
}

Status V4l2Camera::openDevice() {
  fd_ = ::open(cfg_.device.c_str(), O_RDWR | O_NONBLOCK | O_CLOEXEC);
  if (fd_ < 0) return fail(Fault::kIo);
  if (auto s = negotiate(); !s) {
    unmapAndClose();
    return s;
  }
  if (auto s = mapBuffers(); !s) {
    unmapAndClose();
    return s;
  }
  probeControls();
  return {};
}

Status V4l2Camera::negotiate() {
  info_ = V4l2Info{};
  v4l2_capability cap{};
  if (xioctl(fd_, VIDIOC_QUERYCAP, &cap) != 0) return fail(errno == ENOTTY ? Fault::kUnsupported : Fault::kIo);
  const std::uint32_t caps = (cap.capabilities & V4L2_CAP_DEVICE_CAPS) ? cap.device_caps : cap.capabilities;
  if (!(caps & V4L2_CAP_VIDEO_CAPTURE) || !(caps & V4L2_CAP_STREAMING)) return fail(Fault::kUnsupported);
  copyName(info_.driver, cap.driver);
  copyName(info_.card, cap.card);

  for (std::uint32_t i = 0; i < 64; ++i) {
    v4l2_fmtdesc fd{};
    fd.index = i;
    fd.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    if (xioctl(fd_, VIDIOC_ENUM_FMT, &fd) != 0) break;
    ++info_.n_formats;
    if (fd.pixelformat == V4L2_PIX_FMT_YUYV) info_.has_yuyv = true;
  }
  if (!info_.has_yuyv) return fail(Fault::kUnsupported);

  for (std::uint32_t i = 0; i < kV4l2MaxListed; ++i) {
    v4l2_frmsizeenum fs{};
    fs.index = i;
    fs.pixel_format = V4L2_PIX_FMT_YUYV;
    if (xioctl(fd_, VIDIOC_ENUM_FRAMESIZES, &fs) != 0) break;
    if (fs.type == V4L2_FRMSIZE_TYPE_DISCRETE) {
      info_.sizes[info_.n_sizes++] = {static_cast<int>(fs.discrete.width), static_cast<int>(fs.discrete.height)};
    } else {  // stepwise / continuous: keep the range ends
      info_.sizes[info_.n_sizes++] = {static_cast<int>(fs.stepwise.min_width), static_cast<int>(fs.stepwise.min_height)};
      info_.sizes[info_.n_sizes++] = {static_cast<int>(fs.stepwise.max_width), static_cast<int>(fs.stepwise.max_height)};
      break;
    }
  }

  v4l2_format fmt{};
  fmt.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  fmt.fmt.pix.width = static_cast<std::uint32_t>(cfg_.width_px);
  fmt.fmt.pix.height = static_cast<std::uint32_t>(cfg_.height_px);
  fmt.fmt.pix.pixelformat = V4L2_PIX_FMT_YUYV;
  fmt.fmt.pix.field = V4L2_FIELD_NONE;
  if (xioctl(fd_, VIDIOC_S_FMT, &fmt) != 0) return fail(errno == EINVAL ? Fault::kUnsupported : Fault::kIo);
  // The driver may adjust: the firmware needs exactly what was asked for.
  if (fmt.fmt.pix.pixelformat != V4L2_PIX_FMT_YUYV || static_cast<int>(fmt.fmt.pix.width) != cfg_.width_px ||
      static_cast<int>(fmt.fmt.pix.height) != cfg_.height_px ||
      (fmt.fmt.pix.field != V4L2_FIELD_NONE && fmt.fmt.pix.field != V4L2_FIELD_ANY))
    return fail(Fault::kUnsupported);
  info_.width_px = cfg_.width_px;
  info_.height_px = cfg_.height_px;
  info_.stride_bytes = static_cast<int>(fmt.fmt.pix.bytesperline);
  if (info_.stride_bytes < cfg_.width_px * 2) return fail(Fault::kProtocol);

  for (std::uint32_t i = 0; i < kV4l2MaxListed; ++i) {
    v4l2_frmivalenum fi{};
    fi.index = i;
    fi.pixel_format = V4L2_PIX_FMT_YUYV;
    fi.width = fmt.fmt.pix.width;
    fi.height = fmt.fmt.pix.height;
    if (xioctl(fd_, VIDIOC_ENUM_FRAMEINTERVALS, &fi) != 0) break;
    if (fi.type == V4L2_FRMIVAL_TYPE_DISCRETE) {
      if (fi.discrete.numerator != 0)
        info_.fps[info_.n_fps++] = static_cast<float>(fi.discrete.denominator) / static_cast<float>(fi.discrete.numerator);
    } else {
      if (fi.stepwise.min.numerator != 0)
        info_.fps[info_.n_fps++] = static_cast<float>(fi.stepwise.min.denominator) / static_cast<float>(fi.stepwise.min.numerator);
      break;
    }
  }

  v4l2_streamparm parm{};
  parm.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  parm.parm.capture.timeperframe.numerator = 1;
  parm.parm.capture.timeperframe.denominator = static_cast<std::uint32_t>(cfg_.fps);
  if (xioctl(fd_, VIDIOC_S_PARM, &parm) == 0 && parm.parm.capture.timeperframe.numerator != 0) {
    info_.fps_set = static_cast<float>(parm.parm.capture.timeperframe.denominator) /
                    static_cast<float>(parm.parm.capture.timeperframe.numerator);
  }  // a driver without S_PARM streams at its own rate: fps_set stays 0
  return {};
}

Status V4l2Camera::mapBuffers() {
  v4l2_requestbuffers req{};
  req.count = static_cast<std::uint32_t>(cfg_.buffers);
  req.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  req.memory = V4L2_MEMORY_MMAP;
  if (xioctl(fd_, VIDIOC_REQBUFS, &req) != 0) return fail(errno == EINVAL ? Fault::kUnsupported : Fault::kIo);
  if (req.count < 4 || req.count > kV4l2MaxBuffers) return fail(Fault::kUnsupported);
  n_bufs_ = static_cast<int>(req.count);
  const std::size_t min_bytes = static_cast<std::size_t>(info_.stride_bytes) * static_cast<std::size_t>(cfg_.height_px);
  for (int i = 0; i < n_bufs_; ++i) {
    v4l2_buffer b{};
    b.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    b.memory = V4L2_MEMORY_MMAP;
    b.index = static_cast<std::uint32_t>(i);
    if (xioctl(fd_, VIDIOC_QUERYBUF, &b) != 0) return fail(Fault::kIo);
    if (b.length < min_bytes) return fail(Fault::kProtocol);
    void* p = ::mmap(nullptr, b.length, PROT_READ | PROT_WRITE, MAP_SHARED, fd_, b.m.offset);
    if (p == MAP_FAILED) return fail(Fault::kIo);
    bufs_[i] = Buffer{p, b.length, false};
  }
  info_.buffers = n_bufs_;
  return {};
}

Status V4l2Camera::streamOn() {
  queued_ = 0;
  for (int i = 0; i < n_bufs_; ++i) {
    v4l2_buffer b{};
    b.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    b.memory = V4L2_MEMORY_MMAP;
    b.index = static_cast<std::uint32_t>(i);
    if (xioctl(fd_, VIDIOC_QBUF, &b) != 0) return fail(errno == ENODEV ? Fault::kIo : Fault::kProtocol);
    bufs_[i].queued = true;
    ++queued_;
  }
  int type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  if (xioctl(fd_, VIDIOC_STREAMON, &type) != 0) return fail(Fault::kIo);
  streaming_ = true;
  have_seq_ = false;
  return {};
}

Status V4l2Camera::start() {
  if (fd_ < 0) return fail(Fault::kIo);
  if (streaming_) return {};
  want_streaming_ = true;
  return streamOn();
}

void V4l2Camera::markLost() {
  ++stats_.device_lost;
  lost_ = true;
  unmapAndClose();
  backoff_ms_ = cfg_.reopen_backoff_min_ms;
  next_retry_ns_ = clock_.now_ns() + static_cast<std::int64_t>(backoff_ms_) * 1000000;
}

Status V4l2Camera::tryReopen() {
  const std::int64_t now = clock_.now_ns();
  if (now < next_retry_ns_) return fail(Fault::kIo);
  if (auto s = openDevice(); !s || !streamOn()) {
    unmapAndClose();
    backoff_ms_ = backoff_ms_ * 2 > cfg_.reopen_backoff_max_ms ? cfg_.reopen_backoff_max_ms : backoff_ms_ * 2;
    next_retry_ns_ = now + static_cast<std::int64_t>(backoff_ms_) * 1000000;
    return fail(Fault::kIo);
  }
  lost_ = false;
  ++stats_.reopens;
  return {};
}

Result<Frame> V4l2Camera::acquire(int timeout_ms) {
  if (lost_) {
    if (!want_streaming_ || !tryReopen()) return fail(Fault::kIo);
  }
  if (fd_ < 0 || !streaming_) return fail(Fault::kIo);
  if (queued_ == 0) return fail(Fault::kTimeout);  // every buffer is held by the caller
  pollfd p{fd_, POLLIN, 0};
  int r;
  do {
    r = ::poll(&p, 1, timeout_ms < 0 ? 0 : timeout_ms);
  } while (r < 0 && errno == EINTR);
  if (r < 0) return fail(Fault::kIo);
  if (r == 0) return fail(Fault::kTimeout);
  v4l2_buffer b{};
  b.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  b.memory = V4L2_MEMORY_MMAP;
  if (xioctl(fd_, VIDIOC_DQBUF, &b) != 0) {
    if (errno == EAGAIN) return fail(Fault::kTimeout);
    if (errno == ENODEV || errno == EIO || errno == EPIPE) markLost();
    return fail(Fault::kIo);
  }
  const std::int64_t now = clock_.now_ns();
  const int idx = static_cast<int>(b.index);
  if (idx < 0 || idx >= n_bufs_) return fail(Fault::kProtocol);
  bufs_[idx].queued = false;
  --queued_;
  if (have_seq_) {
    // Modular gap: 1 = next frame, k > 1 = k - 1 frames dropped. A repeated (0) or backward
    // (top bit set) sequence is the driver's anomaly, not 2^32 - 1 drops (seen with vivid at
    // 640x360@30 under load).
    const std::uint32_t gap = b.sequence - last_seq_;
    if (gap == 0u || gap >= 0x80000000u) {
      ++stats_.sequence_anomalies;
    } else if (gap > 1u) {
      stats_.dropped += gap - 1u;
    }
  }
  last_seq_ = b.sequence;
  have_seq_ = true;
  const std::size_t need = static_cast<std::size_t>(info_.stride_bytes) * static_cast<std::size_t>(info_.height_px);
  if ((b.flags & V4L2_BUF_FLAG_ERROR) != 0 || b.bytesused < need) {
    ++stats_.error_buffers;
    Frame bad;
    bad.buffer_index = idx;
    release(bad);
    return fail(Fault::kBadFrame);
  }
  Frame f;
  f.image = ImageView{static_cast<const std::uint8_t*>(bufs_[idx].start), info_.width_px, info_.height_px,
                      info_.stride_bytes, PixelFormat::kYuyv};
  const bool mono = (b.flags & V4L2_BUF_FLAG_TIMESTAMP_MASK) == V4L2_BUF_FLAG_TIMESTAMP_MONOTONIC;
  f.t_capture_ns = mono ? static_cast<std::int64_t>(b.timestamp.tv_sec) * 1000000000 + b.timestamp.tv_usec * 1000 : now;
  f.sequence = b.sequence;
  f.buffer_index = idx;
  ++stats_.frames;
  stats_.last_latency_ns = now - f.t_capture_ns;
  return f;
}

void V4l2Camera::release(const Frame& frame) {
  const int idx = frame.buffer_index;
  if (fd_ < 0 || idx < 0 || idx >= n_bufs_ || bufs_[idx].queued) return;
  v4l2_buffer b{};
  b.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  b.memory = V4L2_MEMORY_MMAP;
  b.index = static_cast<std::uint32_t>(idx);
  if (xioctl(fd_, VIDIOC_QBUF, &b) == 0) {
    bufs_[idx].queued = true;
    ++queued_;
  } else if (errno == ENODEV) {
    markLost();
  }
}

void V4l2Camera::stop() {
  want_streaming_ = false;
  if (fd_ >= 0 && streaming_) {
    int type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    (void)xioctl(fd_, VIDIOC_STREAMOFF, &type);  // also dequeues every buffer
  }
  streaming_ = false;
  queued_ = 0;
  for (int i = 0; i < n_bufs_; ++i) bufs_[i].queued = false;
}

void V4l2Camera::unmapAndClose() {
  if (fd_ >= 0 && streaming_) {
    int type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    (void)xioctl(fd_, VIDIOC_STREAMOFF, &type);
  }
  streaming_ = false;
  queued_ = 0;
  for (int i = 0; i < n_bufs_; ++i) {
    if (bufs_[i].start != nullptr) ::munmap(bufs_[i].start, bufs_[i].length);
    bufs_[i] = Buffer{};
  }
  n_bufs_ = 0;
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

void V4l2Camera::close() {
  stop();
  unmapAndClose();
  lost_ = false;
}

void V4l2Camera::probeControls() {
  ctl_ = V4l2ControlSupport{};
  v4l2_queryctrl q{};
  q.id = V4L2_CID_EXPOSURE_AUTO;
  ctl_.exposure_auto = xioctl(fd_, VIDIOC_QUERYCTRL, &q) == 0 && !(q.flags & V4L2_CTRL_FLAG_DISABLED);
  q = v4l2_queryctrl{};
  q.id = V4L2_CID_EXPOSURE_ABSOLUTE;
  ctl_.exposure_absolute = xioctl(fd_, VIDIOC_QUERYCTRL, &q) == 0 && !(q.flags & V4L2_CTRL_FLAG_DISABLED);
  if (ctl_.exposure_absolute) {
    exp_min_ = q.minimum;
    exp_max_ = q.maximum;
  }
  q = v4l2_queryctrl{};
  q.id = V4L2_CID_AUTOGAIN;
  ctl_.autogain = xioctl(fd_, VIDIOC_QUERYCTRL, &q) == 0 && !(q.flags & V4L2_CTRL_FLAG_DISABLED);
  q = v4l2_queryctrl{};
  q.id = V4L2_CID_GAIN;
  ctl_.gain = xioctl(fd_, VIDIOC_QUERYCTRL, &q) == 0 && !(q.flags & V4L2_CTRL_FLAG_DISABLED);
  if (ctl_.gain) {
    gain_default_ = q.default_value > 0 ? q.default_value : 1;
    gain_min_ = q.minimum;
    gain_max_ = q.maximum;
  }
}

Result<ExposureSettings> V4l2Camera::exposure() const {
  if (fd_ < 0) return fail(Fault::kIo);
  if (!ctl_.exposure_auto && !ctl_.exposure_absolute && !ctl_.gain) return fail(Fault::kUnsupported);
  ExposureSettings s;
  v4l2_control c{};
  if (ctl_.exposure_auto) {
    c.id = V4L2_CID_EXPOSURE_AUTO;
    if (xioctl(fd_, VIDIOC_G_CTRL, &c) != 0) return fail(Fault::kIo);
    s.auto_exposure = c.value != V4L2_EXPOSURE_MANUAL && c.value != V4L2_EXPOSURE_SHUTTER_PRIORITY;
  }
  if (ctl_.exposure_absolute) {
    c = v4l2_control{};
    c.id = V4L2_CID_EXPOSURE_ABSOLUTE;
    if (xioctl(fd_, VIDIOC_G_CTRL, &c) != 0) return fail(Fault::kIo);
    s.exposure_ms = static_cast<float>(c.value) * 0.1f;  // 100 us units
  }
  if (ctl_.gain) {
    c = v4l2_control{};
    c.id = V4L2_CID_GAIN;
    if (xioctl(fd_, VIDIOC_G_CTRL, &c) != 0) return fail(Fault::kIo);
    s.gain = static_cast<float>(c.value) / static_cast<float>(gain_default_);
  }
  return s;
}

Status V4l2Camera::setExposure(const ExposureSettings& s) {
  if (!finiteF(s.exposure_ms) || !finiteF(s.gain) || s.exposure_ms < 0.0f || s.gain < 0.0f)
    return fail(Fault::kBadArgument);
  if (fd_ < 0) return fail(Fault::kIo);
  v4l2_control c{};
  if (ctl_.exposure_auto) {
    c.id = V4L2_CID_EXPOSURE_AUTO;
    c.value = s.auto_exposure ? V4L2_EXPOSURE_APERTURE_PRIORITY : V4L2_EXPOSURE_MANUAL;
    if (xioctl(fd_, VIDIOC_S_CTRL, &c) != 0) {
      c.value = s.auto_exposure ? V4L2_EXPOSURE_AUTO : V4L2_EXPOSURE_MANUAL;  // some drivers offer only one auto mode
      if (xioctl(fd_, VIDIOC_S_CTRL, &c) != 0) return fail(Fault::kIo);
    }
  }
  if (ctl_.exposure_absolute && !s.auto_exposure) {
    float units = s.exposure_ms * 10.0f + 0.5f;
    if (units > static_cast<float>(exp_max_)) units = static_cast<float>(exp_max_);
    if (units < static_cast<float>(exp_min_)) units = static_cast<float>(exp_min_);
    c = v4l2_control{};
    c.id = V4L2_CID_EXPOSURE_ABSOLUTE;
    c.value = static_cast<int>(units);
    if (xioctl(fd_, VIDIOC_S_CTRL, &c) != 0) return fail(Fault::kIo);
  }
  if (ctl_.autogain) {
    c = v4l2_control{};
    c.id = V4L2_CID_AUTOGAIN;
    c.value = s.auto_exposure ? 1 : 0;
    if (xioctl(fd_, VIDIOC_S_CTRL, &c) != 0) return fail(Fault::kIo);
  }
  if (ctl_.gain && !(s.auto_exposure && ctl_.autogain)) {
    float v = s.gain * static_cast<float>(gain_default_) + 0.5f;
    if (v > static_cast<float>(gain_max_)) v = static_cast<float>(gain_max_);
    if (v < static_cast<float>(gain_min_)) v = static_cast<float>(gain_min_);
    c = v4l2_control{};
    c.id = V4L2_CID_GAIN;
    c.value = static_cast<int>(v);
    if (xioctl(fd_, VIDIOC_S_CTRL, &c) != 0) return fail(Fault::kIo);
  }
  if (!ctl_.exposure_auto || !ctl_.exposure_absolute || !ctl_.gain) return fail(Fault::kUnsupported);
  return {};
}

}  // namespace ff::hal
