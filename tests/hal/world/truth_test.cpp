// The truth for the failure criterion: the feet's lowest image points agree with the rendered
// shoes (label map), and the optical axis meets the floor where the rig says (the comparison with
// the firmware camera model is in camera_rig_test.cpp).
#include <cmath>

#include "world_test_util.hpp"

namespace ff::hal::world {
namespace {
using test::makeRenderer;
using test::makeWorld;

TEST(Truth, LowestPointIsTheRenderedShoeBottom) {
  const World w = makeWorld(defaultWorldConfig());
  auto r = makeRenderer(w, RenderConfig{});
  int checked = 0;
  for (double t = 2.0; t < 24.0; t += 0.37) {
    const RenderedFrame f = r->render(test::trailing(w, t), t);
    for (int s = 0; s < 2; ++s) {
      const FootPx& fp = f.feetPx[s];
      if (!fp.inView) continue;
      const std::uint8_t lab = personLabel(0, s == 0 ? kLabelLeftShoe : kLabelRightShoe);
      int maxRow = -1;
      for (int y = 0; y < 480; ++y)
        for (int x = 0; x < 640; ++x)
          if (r->labels()[y * 640 + x] == lab) maxRow = y;
      if (maxRow < 0) continue;  // hidden behind the other leg
      // The lowest corner may be hidden by the other foot only if it is the farther one.
      const FootPx& other = f.feetPx[1 - s];
      if (other.inView && other.lowest_px.y_px > fp.lowest_px.y_px &&
          std::fabs(other.lowest_px.x_px - fp.lowest_px.x_px) < 60.0f) continue;
      EXPECT_NEAR(maxRow, fp.lowest_px.y_px, 1.5) << "t " << t << " foot " << s;
      // The sole centre is under the shoe: its pixel shows the shoe.
      const int cx = static_cast<int>(std::lround(fp.contact_px.x_px)), cy = static_cast<int>(std::lround(fp.contact_px.y_px));
      if (cx >= 0 && cx < 640 && cy >= 0 && cy < 480) {
        EXPECT_EQ(r->labels()[cy * 640 + cx], lab) << "t " << t << " foot " << s;
      }
      ++checked;
    }
  }
  EXPECT_GT(checked, 40);
}

TEST(Truth, CentreRayHitsTheGroundAtHOverTanTilt) {
  const World w = makeWorld(defaultWorldConfig());
  RenderConfig rc;
  auto r = makeRenderer(w, rc);
  const CameraRig& m = rc.camera;
  const double ahead = m.forward_m + m.height_m / std::tan(m.tilt_rad);
  const auto px = r->project(Pose2{0.0, 0.0, 0.0}, Vec3{ahead, 0.0, 0.0});
  ASSERT_TRUE(px.has_value());
  EXPECT_NEAR(px->x_px, rc.camera.cx_px, 1e-6);
  EXPECT_NEAR(px->y_px, rc.camera.cy_px, 1e-6);
  EXPECT_FALSE(r->project(Pose2{}, Vec3{-1.0, 0.0, 0.0}).has_value());  // behind the camera
}

}  // namespace
}  // namespace ff::hal::world
