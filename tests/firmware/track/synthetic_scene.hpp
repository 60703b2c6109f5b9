#pragma once
// Tiny deterministic renderer for the track tests: a textured floor (two-tone tiles plus pixel
// noise, an optional static patch), optionally a person (two legs in trousers ending in two
// shoes), a brightness factor.
// Output RGB24 or YUYV (BT.601 limited range, the inverse of colour/yuv_to_rgb.hpp's formula).
// Test-only (allocates).
#include <algorithm>
#include <cstdint>
#include <vector>

#include "footfollow/core/image.hpp"
#include "footfollow/core/detmath.hpp"
#include "footfollow/core/rng.hpp"

namespace ff::track::test {

struct Rgb { int r, g, b; };

struct ShoeSpec {
  float cx_px = 0;      // centre x
  float bottom_px = 0;  // bottom edge (exclusive): the shoe covers rows [bottom - h, bottom)
  float w_px = 48, h_px = 28;
  bool covered = false;  // hidden behind the other leg: drawn in the trousers' colour
};

struct Scene {
  int width = 640, height = 480;
  float brightness = 1.0f;      // multiplies every colour (light falling)
  std::uint64_t noise_seed = 7;
  int noise_amp = 6;            // uniform pixel noise +- amp (before brightness)
  bool person = false;
  bool legs = true;             // trousers above each shoe up to the top of the image
  ShoeSpec shoe[2]{};
  Rgb shoe_rgb{200, 40, 40};
  Rgb trouser_rgb{40, 60, 130};
  Rgb floor_a{150, 140, 118}, floor_b{128, 120, 100};
  int tile_px = 16;
  // A static patch on the floor (x0, y0, x1, y1; empty: none) striped 2 px wide in patch_rgb and
  // the floor: with the shoes' colour it matches them about half as well as a shoe does.
  int patch[4] = {0, 0, 0, 0};
  Rgb patch_rgb{200, 40, 40};
};

inline bool inShoe(const ShoeSpec& s, int x, int y) {
  return static_cast<float>(x) + 0.5f >= s.cx_px - 0.5f * s.w_px && static_cast<float>(x) + 0.5f < s.cx_px + 0.5f * s.w_px &&
         static_cast<float>(y) >= s.bottom_px - s.h_px && static_cast<float>(y) < s.bottom_px;
}
inline bool inLeg(const ShoeSpec& s, int x, int y) {
  const float lw = 0.7f * s.w_px;
  return static_cast<float>(x) + 0.5f >= s.cx_px - 0.5f * lw && static_cast<float>(x) + 0.5f < s.cx_px + 0.5f * lw &&
         static_cast<float>(y) < s.bottom_px - s.h_px;
}

// RGB24, row-major, stride 3*width.
inline std::vector<std::uint8_t> renderRgb(const Scene& sc) {
  std::vector<std::uint8_t> img(static_cast<std::size_t>(3 * sc.width * sc.height));
  Pcg32 rng(sc.noise_seed, 99);
  for (int y = 0; y < sc.height; ++y)
    for (int x = 0; x < sc.width; ++x) {
      Rgb c = ((x / sc.tile_px + y / sc.tile_px) % 2 == 0) ? sc.floor_a : sc.floor_b;
      if (x >= sc.patch[0] && x < sc.patch[2] && y >= sc.patch[1] && y < sc.patch[3] && (x / 2) % 2 == 0) c = sc.patch_rgb;
      if (sc.person) {
        for (int f = 0; f < 2; ++f) {
          if (inShoe(sc.shoe[f], x, y)) c = sc.shoe[f].covered ? sc.trouser_rgb : sc.shoe_rgb;
          else if (sc.legs && inLeg(sc.shoe[f], x, y)) c = sc.trouser_rgb;
        }
      }
      const int n = static_cast<int>(rng.below(static_cast<std::uint32_t>(2 * sc.noise_amp + 1))) - sc.noise_amp;
      const auto put = [&](int v) {
        const float s = static_cast<float>(v + n) * sc.brightness;
        return static_cast<std::uint8_t>(std::clamp(static_cast<int>(s + 0.5f), 0, 255));
      };
      std::uint8_t* p = &img[static_cast<std::size_t>(3 * (y * sc.width + x))];
      p[0] = put(c.r);
      p[1] = put(c.g);
      p[2] = put(c.b);
    }
  return img;
}

// 1 on shoe pixels (the ground-truth mask for learning), stride = width.
inline std::vector<std::uint8_t> shoeMask(const Scene& sc) {
  std::vector<std::uint8_t> m(static_cast<std::size_t>(sc.width * sc.height), 0);
  for (int y = 0; y < sc.height; ++y)
    for (int x = 0; x < sc.width; ++x)
      m[static_cast<std::size_t>(y * sc.width + x)] = (inShoe(sc.shoe[0], x, y) || inShoe(sc.shoe[1], x, y)) ? 1 : 0;
  return m;
}

// RGB24 -> YUYV 4:2:2 (BT.601 limited range; U, V from the mean of the pair).
inline std::vector<std::uint8_t> rgbToYuyv(const std::vector<std::uint8_t>& rgb, int w, int h) {
  std::vector<std::uint8_t> out(static_cast<std::size_t>(2 * w * h));
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; x += 2) {
      const std::uint8_t* p = &rgb[static_cast<std::size_t>(3 * (y * w + x))];
      const int r0 = p[0], g0 = p[1], b0 = p[2], r1 = p[3], g1 = p[4], b1 = p[5];
      const auto Y = [](int r, int g, int b) { return std::clamp(((66 * r + 129 * g + 25 * b + 128) >> 8) + 16, 0, 255); };
      const int r = (r0 + r1 + 1) / 2, g = (g0 + g1 + 1) / 2, b = (b0 + b1 + 1) / 2;
      const int u = std::clamp(((-38 * r - 74 * g + 112 * b + 128) >> 8) + 128, 0, 255);
      const int v = std::clamp(((112 * r - 94 * g - 18 * b + 128) >> 8) + 128, 0, 255);
      std::uint8_t* q = &out[static_cast<std::size_t>(2 * (y * w + x))];
      q[0] = static_cast<std::uint8_t>(Y(r0, g0, b0));
      q[1] = static_cast<std::uint8_t>(u);
      q[2] = static_cast<std::uint8_t>(Y(r1, g1, b1));
      q[3] = static_cast<std::uint8_t>(v);
    }
  return out;
}

inline ImageView rgbView(const std::vector<std::uint8_t>& buf, int w, int h) {
  return ImageView{buf.data(), w, h, 3 * w, PixelFormat::kRgb24};
}
inline ImageView yuyvView(const std::vector<std::uint8_t>& buf, int w, int h) {
  return ImageView{buf.data(), w, h, 2 * w, PixelFormat::kYuyv};
}

// A rendered frame: its bytes and the view over them (the view points into buf: do not copy
// a Frame and keep the old view).
struct Frame {
  std::vector<std::uint8_t> buf;
  ImageView view;
};

// A walking pair of feet: body centre sways left/right, the feet alternate forward/back (up/down
// in the image). t_s in seconds.
inline void walk(Scene& sc, double t_s) {
  constexpr double kTwoPi = 6.283185307179586;
  const double cx = 320.0 + 90.0 * detmath::sin(kTwoPi * t_s / 4.0);
  const double dy = 18.0 * detmath::sin(kTwoPi * t_s / 1.1);
  sc.person = true;
  sc.shoe[0].cx_px = static_cast<float>(cx - 45.0);
  sc.shoe[1].cx_px = static_cast<float>(cx + 45.0);
  sc.shoe[0].bottom_px = static_cast<float>(410.0 + dy);
  sc.shoe[1].bottom_px = static_cast<float>(410.0 - dy);
}

}  // namespace ff::track::test
