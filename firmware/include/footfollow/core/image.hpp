#pragma once
// Non-owning views of frames and feature maps. The firmware never owns camera memory: the HAL
// hands it a view of a driver buffer (or a sim buffer) for the duration of one step.
//
// Pixel and image coordinate convention (used everywhere in firmware/):
//
//     (0,0) +-------------> x  (columns, px)
//           |
//           |     image centre (cx, cy) = O_i of the paper
//           |
//           v  y  (rows, px; DOWN is positive: the ground contact of a foot is its LARGEST y)
//
// Buffers are row-major with a stride in bytes (>= width * bytesPerPixel). YUYV 4:2:2 packs two
// pixels in 4 bytes [Y0 U Y1 V]; widths are even.
// Thread: any. Deterministic: yes.
#include <cstddef>
#include <cstdint>

namespace ff {

enum class PixelFormat : std::uint8_t {
  kYuyv = 0,   // YUYV 4:2:2, BT.601 limited range (what UVC webcams send)
  kRgb24 = 1,  // R, G, B bytes
  kBgr24 = 2,  // B, G, R bytes (OpenCV's order)
};

constexpr int bytesPerPixel(PixelFormat f) noexcept { return f == PixelFormat::kYuyv ? 2 : 3; }

struct ImageView {
  const std::uint8_t* data = nullptr;
  int width_px = 0;
  int height_px = 0;
  int stride_bytes = 0;
  PixelFormat format = PixelFormat::kYuyv;

  [[nodiscard]] const std::uint8_t* row(int y) const noexcept { return data + static_cast<std::ptrdiff_t>(y) * stride_bytes; }
  [[nodiscard]] bool valid() const noexcept {
    return data != nullptr && width_px > 0 && height_px > 0 &&
           std::int64_t{stride_bytes} >= std::int64_t{width_px} * bytesPerPixel(format) &&  // 64-bit: no overflow
           (format != PixelFormat::kYuyv || width_px % 2 == 0);
  }
};

// A per-pixel feature code map (H' bin, RGB bin, ...). 0xFFFF marks an undefined pixel.
// Row-major with stride in elements.
struct FeatureView {
  std::uint16_t* data = nullptr;
  int width_px = 0;
  int height_px = 0;
  int stride = 0;  // elements per row

  [[nodiscard]] std::uint16_t* row(int y) const noexcept { return data + static_cast<std::ptrdiff_t>(y) * stride; }
  [[nodiscard]] std::uint16_t at(int x, int y) const noexcept { return row(y)[x]; }
};

struct ConstFeatureView {
  const std::uint16_t* data = nullptr;
  int width_px = 0;
  int height_px = 0;
  int stride = 0;

  ConstFeatureView() = default;
  ConstFeatureView(const std::uint16_t* d, int w, int h, int s) : data(d), width_px(w), height_px(h), stride(s) {}
  ConstFeatureView(const FeatureView& v) : data(v.data), width_px(v.width_px), height_px(v.height_px), stride(v.stride) {}  // NOLINT
  [[nodiscard]] const std::uint16_t* row(int y) const noexcept { return data + static_cast<std::ptrdiff_t>(y) * stride; }
  [[nodiscard]] std::uint16_t at(int x, int y) const noexcept { return row(y)[x]; }
};

inline constexpr std::uint16_t kUndefinedFeature = 0xFFFF;

// An axis-aligned rectangle in pixels, [x0, x1) x [y0, y1).
struct RectPx {
  int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  [[nodiscard]] int width() const noexcept { return x1 - x0; }
  [[nodiscard]] int height() const noexcept { return y1 - y0; }
  [[nodiscard]] bool empty() const noexcept { return x1 <= x0 || y1 <= y0; }
};

struct PointPx {
  float x_px = 0.0f;
  float y_px = 0.0f;
};

}  // namespace ff
