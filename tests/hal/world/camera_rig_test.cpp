// The world's camera rig against the firmware's camera model (ff::camera::CameraModel): with the
// same parameters they must agree on where a floor point appears (the two are written
// independently, so this checks both); with the firmware's f 10 % too long they must disagree
// exactly as a pinhole with the wrong focal length predicts.
#include <cmath>

#include "world_test_util.hpp"

#ifdef FF_TEST_HAVE_FW_CAMERA
#include "footfollow/camera/camera_model.hpp"

namespace ff::hal::world {
namespace {

camera::CameraParams firmwareParams(const CameraRig& r) {
  camera::CameraParams p;
  p.intrinsics = {r.f_px, r.cx_px, r.cy_px};
  p.mount = {r.height_m, r.tilt_rad, r.forward_m, r.lateral_m};
  return p;
}

camera::CameraModel model(const camera::CameraParams& p) {
  auto m = camera::CameraModel::create(p);
  EXPECT_TRUE(m.has_value());
  return *m;
}

// A floor point given in the robot's axle frame (x_m right, z_m forward) in the world frame.
Vec3 worldFromAxle(const Pose2& robot, camera::GroundPoint g) {
  const double c = std::cos(robot.theta_rad), s = std::sin(robot.theta_rad);
  return Vec3{robot.x_m + g.z_m * c + g.x_m * s, robot.y_m + g.z_m * s - g.x_m * c, 0.0};
}

// The firmware's pixel (core image coordinates) of a floor point.
Vec2 firmwarePx(const camera::CameraModel& m, camera::GroundPoint g) {
  const auto c = m.centredFromGround(g);
  EXPECT_TRUE(c.has_value());
  return Vec2{c->x + m.params().intrinsics.cx_px, c->y + m.params().intrinsics.cy_px};
}

TEST(CameraRig, DefaultsAreTheFirmwareDefaults) {
  const CameraRig r;
  const camera::CameraParams p;
  EXPECT_EQ(r.f_px, p.intrinsics.f_px);
  EXPECT_EQ(r.cx_px, p.intrinsics.cx_px);
  EXPECT_EQ(r.cy_px, p.intrinsics.cy_px);
  EXPECT_EQ(r.height_m, p.mount.height_m);
  EXPECT_EQ(r.tilt_rad, p.mount.tilt_rad);
  EXPECT_EQ(r.forward_m, p.mount.forward_m);
  EXPECT_EQ(r.lateral_m, p.mount.lateral_m);
}

TEST(CameraRig, FloorPointsProjectAsInTheFirmwareModel) {
  CameraRig tilted;
  tilted.tilt_rad = 0.55;
  tilted.height_m = 0.5;
  CameraRig offset;
  offset.f_px = 640.0;
  offset.cx_px = 322.25;
  offset.cy_px = 236.0;
  offset.forward_m = 0.31;
  offset.lateral_m = -0.06;
  const Pose2 poses[] = {{0.0, 0.0, 0.0}, {2.0, -0.3, 0.4}, {-7.5, 1.2, -2.9}};
  int checked = 0;
  for (const CameraRig& rig : {CameraRig{}, tilted, offset}) {
    const camera::CameraModel fw = model(firmwareParams(rig));
    for (const Pose2& robot : poses) {
      const CameraFrame cf = cameraFrame(rig, robot);
      for (double z = 0.6; z < 4.0; z += 0.37) {
        for (double x = -1.0; x <= 1.0; x += 0.25) {
          const camera::GroundPoint g{x, z};
          const auto w = projectPx(rig, cf, worldFromAxle(robot, g));
          ASSERT_TRUE(w.has_value());
          const Vec2 f = firmwarePx(fw, g);
          EXPECT_NEAR(w->x, f.x, 1e-9) << x << " " << z;
          EXPECT_NEAR(w->y, f.y, 1e-9) << x << " " << z;
          // And the firmware's ray through the world's pixel meets the floor at the point.
          const auto back = fw.groundFromCentred(fw.centred(w->x, w->y));
          ASSERT_TRUE(back.has_value());
          EXPECT_NEAR(back->x_m, x, 1e-9);
          EXPECT_NEAR(back->z_m, z, 1e-9);
          ++checked;
        }
      }
    }
  }
  EXPECT_GT(checked, 500);
}

TEST(CameraRig, FeetTruthAgreesWithTheFirmwareModel) {
  const World w = test::makeWorld(defaultWorldConfig());
  RenderConfig rc;
  rc.sensor.width_px = 320;  // the truth does not depend on the image size beyond inView
  rc.sensor.height_px = 240;
  rc.camera.f_px = 250.0;
  rc.camera.cx_px = 159.5;
  rc.camera.cy_px = 119.5;
  auto r = test::makeRenderer(w, rc);
  const camera::CameraModel fw = model(firmwareParams(rc.camera));
  int checked = 0;
  for (double t = 2.0; t < 20.0; t += 0.53) {
    const Pose2 robot = test::trailing(w, t);
    const RenderedFrame f = r->render(robot, t);
    for (int s = 0; s < 2; ++s) {
      const BoxPrim& b = f.target.shoes[s];
      if (b.base.z != 0.0 || !f.feetPx[s].inView) continue;  // the firmware's model sees the floor only
      // World to axle frame: X' right, Z' forward.
      const double c = std::cos(robot.theta_rad), sn = std::sin(robot.theta_rad);
      const auto axle = [&](double wx, double wy) {
        const double dx = wx - robot.x_m, dy = wy - robot.y_m;
        return camera::GroundPoint{dx * sn - dy * c, dx * c + dy * sn};
      };
      const Vec2 contact = firmwarePx(fw, axle(b.base.x, b.base.y));
      // The truth is float: agreement to float rounding of a few hundred px (ulp 3e-5 px).
      EXPECT_NEAR(f.feetPx[s].contact_px.x_px, contact.x, 1e-4);
      EXPECT_NEAR(f.feetPx[s].contact_px.y_px, contact.y, 1e-4);
      // The lowest point: the largest image y over the sole's four floor corners.
      const double cy = std::cos(b.yaw_rad), sy = std::sin(b.yaw_rad);
      double vmax = -1e30;
      for (int i = 0; i < 4; ++i) {
        const double lx = (i & 1) ? b.halfLength_m : -b.halfLength_m, ly = (i & 2) ? b.halfWidth_m : -b.halfWidth_m;
        const Vec2 q = firmwarePx(fw, axle(b.base.x + cy * lx - sy * ly, b.base.y + sy * lx + cy * ly));
        vmax = q.y > vmax ? q.y : vmax;
      }
      EXPECT_NEAR(f.feetPx[s].lowest_px.y_px, vmax, 1e-4);
      ++checked;
    }
  }
  EXPECT_GT(checked, 15);
}

TEST(CameraRig, AFirmwareFocalLengthTenPercentLongDisagreesAsPredicted) {
  const CameraRig rig;
  camera::CameraParams wrong = firmwareParams(rig);
  wrong.intrinsics.f_px *= 1.1;
  const camera::CameraModel fw = model(wrong);
  const Pose2 robot{1.0, 0.2, 0.3};
  const CameraFrame cf = cameraFrame(rig, robot);
  for (double z = 0.8; z < 3.0; z += 0.2) {
    for (double x = -0.6; x <= 0.6; x += 0.3) {
      const camera::GroundPoint g{x, z};
      const auto w = projectPx(rig, cf, worldFromAxle(robot, g));
      ASSERT_TRUE(w.has_value());
      // The firmware's image of the point is the world's scaled by 1.1 about the principal point.
      const Vec2 f = firmwarePx(fw, g);
      EXPECT_NEAR(f.x - rig.cx_px, 1.1 * (w->x - rig.cx_px), 1e-9);
      EXPECT_NEAR(f.y - rig.cy_px, 1.1 * (w->y - rig.cy_px), 1e-9);
      // Reading the world's pixel, the firmware sees the ray at atan(y / 1.1 f) below the optical
      // axis instead of atan(y / f): the floor point it reconstructs, in closed form.
      const double yc = w->y - rig.cy_px, xc = w->x - rig.cx_px, f11 = 1.1 * rig.f_px;
      const double down = rig.tilt_rad + std::atan(yc / f11);  // the ray's angle below the horizontal
      const double zWant = rig.forward_m + rig.height_m / std::tan(down);
      const double xWant = rig.lateral_m + xc * rig.height_m / (std::hypot(yc, f11) * std::sin(down));
      const auto back = fw.groundFromCentred(fw.centred(w->x, w->y));
      ASSERT_TRUE(back.has_value());
      EXPECT_NEAR(back->z_m, zWant, 1e-9) << x << " " << z;
      EXPECT_NEAR(back->x_m, xWant, 1e-9) << x << " " << z;
      // Below the image centre (nearer than the optical axis' floor point) it sees the foot
      // farther away, above it nearer; on the centre row it is right.
      const double zAxis = fw.targetGround().z_m;
      if (z < zAxis - 1e-6) {
        EXPECT_GT(back->z_m, z);
      } else if (z > zAxis + 1e-6) {
        EXPECT_LT(back->z_m, z);
      }
    }
  }
  // At the principal point both agree: the optical axis is the same ray.
  const camera::GroundPoint axis = model(firmwareParams(rig)).targetGround();
  EXPECT_NEAR(fw.targetGround().z_m, axis.z_m, 1e-12);
}

}  // namespace
}  // namespace ff::hal::world
#endif
