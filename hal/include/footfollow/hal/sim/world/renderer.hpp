#pragma once
// WorldRenderer: what the robot's camera sees. Given the robot pose (world frame, from odometry)
// and a simulated time, it casts one ray per pixel from the world's own tilted camera
// (RenderConfig::camera, a CameraRig: f, principal point, height, tilt down, forward and lateral
// offsets from the axle centre) into the corridor box, the shoe boxes and the leg cylinders,
// shades the hit (Lambertian, illuminance at the hit's x, lighting-geometry factor, soft contact
// shadows around the feet, occlusion near the floor for the legs), blurs it by the lens/optical
// low-pass PSF ([1 2 1]^2/16) and feeds the mean electrons of each pixel to the
// RadiometricSensor, which returns a YUYV (and BGR) frame.
// The person is posed at the middle of the exposure (no motion blur, no rolling shutter).
// The default row-pass tracer computes exactly the same radiance as the per-pixel reference
// (RenderConfig::referenceTracer), so the frames are bit-identical; it only skips the work.
// Truth: the feet's sole centres and their lowest image points (the largest image y of each shoe
// box, exact for a box) for the failure criterion; a label map tells which object each pixel shows.
// Thread: one owner. Deterministic: yes, for the seed and the sequence of render() calls.
// Allocation: create() only; render() allocates nothing.
#include <array>
#include <cstdint>
#include <memory>

#include "footfollow/core/image.hpp"
#include "footfollow/core/result.hpp"
#include "footfollow/hal/sim/world/camera_rig.hpp"
#include "footfollow/hal/sim/world/sensor_model.hpp"
#include "footfollow/hal/sim/world/world.hpp"

namespace ff::hal::world {
namespace detail {
class RowTracer;
}

// Label map values.
enum Label : std::uint8_t {
  kLabelFloor = 0,
  kLabelWall = 1,
  kLabelCeiling = 2,
  // person p (0 = target): 10 * (p + 1) + part
  kLabelLeftShoe = 0,
  kLabelRightShoe = 1,
  kLabelLeftLeg = 2,
  kLabelRightLeg = 3,
};
constexpr std::uint8_t personLabel(int person, int part) noexcept { return static_cast<std::uint8_t>(10 * (person + 1) + part); }

struct RenderConfig {
  CameraRig camera{};             // the camera the robot really has (the firmware has its own model)
  SensorConfig sensor{};
  bool labels = true;             // fill the label map
  int geometryBlock_px = 1;       // 1: a ray per pixel; 2: a ray per 2x2 Bayer block (4x fewer rays)
  // false (default): row-pass tracer (background for the whole row, then the person primitives
  // and contact shadows only inside their image bounds). true: the original per-pixel ray caster,
  // kept as the reference the fast path must match bit for bit (tests); ~3x slower.
  bool referenceTracer = false;
};

struct FootPx {
  PointPx contact_px;   // sole centre projected
  PointPx lowest_px;    // x of the sole centre, largest y over the shoe box's corners
  bool inView = false;  // lowest point inside the image and in front of the camera
};

struct RenderedFrame {
  bool valid = true;              // false: non-finite pose or time; the frame is black, no truth
  ImageView yuyv;
  ImageView bgr;                  // empty if the sensor's bgrOutput is off
  FrameExposure exposure;
  double t_s = 0.0;               // start of exposure
  double illuminance_lx = 0.0;    // steady illuminance under the target's body (for logs)
  PersonPose target;              // the followed person at mid-exposure
  std::array<FootPx, 2> feetPx{};
};

class WorldRenderer {
 public:
  [[nodiscard]] static Result<std::unique_ptr<WorldRenderer>> create(const World& world, const RenderConfig& c,
                                                                     const char** why = nullptr);
  // Renders the frame whose exposure starts at t_s, from robot pose `robot`. A non-finite pose or
  // time (or |theta| > 1e6 rad, |t| > 1e8 s) gives valid = false and a black frame, never a crash.
  RenderedFrame render(const Pose2& robot, double t_s) noexcept;
  // Projects a world point (projectPx() rounded to float); Fault::kNearHorizon if behind (or
  // almost at) the camera plane.
  [[nodiscard]] Result<PointPx> project(const Pose2& robot, Vec3 p_world) const noexcept;
  // Truth of one foot in the image.
  [[nodiscard]] FootPx footPx(const Pose2& robot, const BoxPrim& shoe) const noexcept;
  [[nodiscard]] const std::uint8_t* labels() const noexcept { return labels_.get(); }
  [[nodiscard]] RadiometricSensor& sensor() noexcept { return *sensor_; }
  [[nodiscard]] int width() const noexcept { return w_; }
  [[nodiscard]] int height() const noexcept { return h_; }
  void reset() noexcept { sensor_->reset(); }

  [[nodiscard]] const CameraRig& rig() const noexcept { return c_.camera; }
  [[nodiscard]] CameraFrame cameraFrame(const Pose2& robot) const noexcept { return world::cameraFrame(c_.camera, robot); }

 private:
  WorldRenderer(const World& w, const RenderConfig& c) noexcept : world_(w), c_(c) {}
  RenderedFrame blankFrame(double t_s) noexcept;
  void tracePerPixel(detail::RowTracer& tracer, const CameraFrame& cf) noexcept;
  void blurAndExpose(int row) noexcept;
  void traceBlocks(detail::RowTracer& tracer, const CameraFrame& cf) noexcept;
  const World& world_;
  RenderConfig c_;
  int w_ = 0, h_ = 0;
  std::unique_ptr<RadiometricSensor> sensor_;
  std::unique_ptr<std::uint8_t[]> labels_;
  std::unique_ptr<float[]> row_;
  std::unique_ptr<float[]> rgbRing_;  // 3 rows of per-pixel RGB radiance (blur input)
  // Row-pass tracer scratch (one image row of rays each).
  std::unique_ptr<float[]> rgbBlock_;   // 2x2 mode: RGB per ray
  std::unique_ptr<float[]> vsum_;       // vertical [1 2 1] sums of one row, RGB interleaved
  std::unique_ptr<double[]> rayT_;      // background hit distance per ray
  std::unique_ptr<double[]> floorX_;    // floor hit x, y per ray (floor rays only)
  std::unique_ptr<double[]> floorY_;
  std::unique_ptr<std::uint8_t[]> labBlock_;  // 2x2 mode: label per ray
  std::unique_ptr<std::int32_t[]> surf_;  // 0 floor, 1 side wall, 2 end wall, 3 ceiling, 4 person
};

}  // namespace ff::hal::world
