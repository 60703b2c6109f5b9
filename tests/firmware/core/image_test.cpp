// ImageView::valid(): the stride check is computed in 64 bits (a huge width must not overflow).
#include <gtest/gtest.h>

#include <cstdint>

#include "footfollow/core/image.hpp"

namespace ff {
namespace {

TEST(ImageView, ValidFrame) {
  const std::uint8_t byte = 0;
  EXPECT_TRUE((ImageView{&byte, 640, 480, 1280, PixelFormat::kYuyv}.valid()));
  EXPECT_TRUE((ImageView{&byte, 640, 480, 1920, PixelFormat::kRgb24}.valid()));
  EXPECT_FALSE((ImageView{&byte, 640, 480, 1279, PixelFormat::kYuyv}.valid()));
  EXPECT_FALSE((ImageView{&byte, 641, 480, 1282, PixelFormat::kYuyv}.valid()));
  EXPECT_FALSE((ImageView{nullptr, 640, 480, 1280, PixelFormat::kYuyv}.valid()));
}

TEST(ImageView, HugeWidthDoesNotOverflowTheStrideCheck) {
  const std::uint8_t byte = 0;
  // 2^30 px * 2 bytes and 8e8 px * 3 bytes overflow int: in int the product wraps negative and
  // any stride passed.
  EXPECT_FALSE((ImageView{&byte, 1 << 30, 1, 64, PixelFormat::kYuyv}.valid()));
  EXPECT_FALSE((ImageView{&byte, 800'000'000, 1, 64, PixelFormat::kRgb24}.valid()));
  EXPECT_FALSE((ImageView{&byte, 2'147'483'646, 1, 2'147'483'647, PixelFormat::kBgr24}.valid()));
  EXPECT_TRUE((ImageView{&byte, 1'000'000'000, 1, 2'000'000'000, PixelFormat::kYuyv}.valid()));
}

}  // namespace
}  // namespace ff
