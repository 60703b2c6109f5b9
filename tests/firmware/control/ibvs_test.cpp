#include "footfollow/control/ibvs.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>

#include "firmware/control/kinematic_sim.hpp"
#include "footfollow/control/limits.hpp"

namespace {
using namespace ff::control;
using ff::Fault;
using ff::camera::CameraModel;
using ff::camera::GroundPoint;
using ff::camera::Vec2;

IbvsController nominalIbvs(IbvsConfig cfg = {}) { return *IbvsController::create(fftest::nominalCamera(), cfg); }

TEST(Ibvs, ZeroAtTheTarget) {
  const IbvsController c = nominalIbvs();
  auto out = c.step(Vec2{0.0, 0.0});
  ASSERT_TRUE(out.has_value());
  EXPECT_NEAR(out->u.v_mps, 0.0, 1e-12);
  EXPECT_NEAR(out->u.w_radps, 0.0, 1e-12);
}

TEST(Ibvs, SignsFollowThePerson) {
  const IbvsController c = nominalIbvs();
  const CameraModel& m = c.model();
  // Feet farther than the goal (higher in the image): drive forward, no turn.
  auto far = c.step(*m.centredFromGround(GroundPoint{0.0, 2.5}));
  ASSERT_TRUE(far.has_value());
  EXPECT_GT(far->u.v_mps, 0.0);
  EXPECT_NEAR(far->u.w_radps, 0.0, 1e-12);
  // Nearer: back off (the limiter then blocks reversing by default).
  auto near = c.step(*m.centredFromGround(GroundPoint{0.0, 0.8}));
  EXPECT_LT(near->u.v_mps, 0.0);
  // Feet to the right (+X'): turn right, i.e. w < 0 (CCW positive).
  auto right = c.step(*m.centredFromGround(GroundPoint{0.4, m.targetGround().z_m}));
  EXPECT_LT(right->u.w_radps, 0.0);
  auto left = c.step(*m.centredFromGround(GroundPoint{-0.4, m.targetGround().z_m}));
  EXPECT_GT(left->u.w_radps, 0.0);
}

TEST(Ibvs, RejectsBadConfigAndInput) {
  IbvsConfig cfg;
  cfg.lambda_v = 0.0;
  EXPECT_EQ(IbvsController::create(fftest::nominalCamera(), cfg).error(), Fault::kBadArgument);
  cfg = {};
  cfg.lambda_w = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(IbvsController::create(fftest::nominalCamera(), cfg).error(), Fault::kBadArgument);
  cfg = {};
  cfg.min_virtual_y_px = 400.0;  // the goal itself would be inside the guard
  EXPECT_EQ(IbvsController::create(fftest::nominalCamera(), cfg).error(), Fault::kBadArgument);
  const IbvsController c = nominalIbvs();
  EXPECT_EQ(c.step(Vec2{std::numeric_limits<double>::quiet_NaN(), 0.0}).error(), Fault::kBadArgument);
  EXPECT_EQ(c.step(Vec2{0.0, std::numeric_limits<double>::infinity()}).error(), Fault::kBadArgument);
}

TEST(Ibvs, HorizonGuardGivesAStatusNeverAHugeCommand) {
  const IbvsController c = nominalIbvs();
  const double f = c.model().f_px(), H = c.model().H_m();
  const double y_min = c.config().min_virtual_y_px;
  // Directly in virtual coordinates: y' below the guard, zero, negative.
  for (double y : {y_min - 0.01, 1.0, 1e-9, 0.0, -1e-9, -50.0}) {
    EXPECT_EQ(c.law(Vec2{30.0, y}, c.virtualTarget()).error(), Fault::kNearHorizon) << y;
  }
  EXPECT_TRUE(c.law(Vec2{30.0, y_min}, c.virtualTarget()).has_value());
  // Scan every row of the tilted image (and beyond): either kNearHorizon, or the command of the
  // closed form v = lambda_v (rho^2/Z* - Z), w = -lambda_w X/Z* (docs/control.md) at a ground
  // point no farther than f H / y_min. Never anything else, never non-finite.
  const double z_max = f * H / y_min;
  const double zs = c.model().targetGround().z_m;
  int guarded = 0, ok = 0;
  double v_peak = 0.0;
  for (double y = -400.0; y <= 240.0; y += 0.25) {
    for (double x : {-320.0, -100.0, 0.0, 100.0, 320.0}) {
      auto out = c.step(Vec2{x, y});
      if (!out) {
        EXPECT_EQ(out.error(), Fault::kNearHorizon);
        ++guarded;
        continue;
      }
      ++ok;
      ASSERT_TRUE(out->u.isFinite());
      const double X = out->ground.x_m, Z = out->ground.z_m;
      ASSERT_LE(Z, z_max * (1.0 + 1e-12));
      const double v_cf = 0.6 * ((X * X + Z * Z) / zs - Z), w_cf = -1.8 * X / zs;
      ASSERT_NEAR(out->u.v_mps, v_cf, 1e-9 * (1.0 + std::abs(v_cf))) << x << "," << y;
      ASSERT_NEAR(out->u.w_radps, w_cf, 1e-9 * (1.0 + std::abs(w_cf))) << x << "," << y;
      v_peak = std::max(v_peak, std::abs(out->u.v_mps));
    }
  }
  std::printf("horizon guard y' >= %.0f px: farthest followed Z' = %.2f m, peak raw |v| = %.1f m/s\n", y_min, z_max, v_peak);
  EXPECT_GT(guarded, 100);
  EXPECT_GT(ok, 1000);
}

// ---- Closed-loop decay (paper eq. 8) -------------------------------------------------------
// Continuous-time check: the target P is stationary, P moves in the axle frame by eq. 2, the law
// is applied without limits, RK4 with dt = 1 ms.
struct DecayRun {
  double max_dev_x = 0.0, max_dev_y = 0.0;  // max |e'_i(t) - e'_i(0) exp(-lambda_i t)| (px)
  Vec2 e0{}, e_end{};
};

DecayRun runDecay(const IbvsController& c, double X0, double Z0, double lam_x, double lam_y, double T) {
  const CameraModel& m = c.model();
  const Vec2 t = c.virtualTarget();
  auto rhs = [&](double X, double Z, double& dX, double& dZ) {
    const Vec2 s = *m.virtualFromGround(GroundPoint{X, Z});
    const VelocityCommand u = *c.law(s, t);
    dX = Z * u.w_radps;
    dZ = -u.v_mps - X * u.w_radps;
  };
  DecayRun r;
  const Vec2 s0 = *m.virtualFromGround(GroundPoint{X0, Z0});
  r.e0 = Vec2{s0.x - t.x, s0.y - t.y};
  double X = X0, Z = Z0;
  const double dt = 1e-3;
  const int n = static_cast<int>(T / dt + 0.5);
  for (int i = 1; i <= n; ++i) {
    double k1x, k1z, k2x, k2z, k3x, k3z, k4x, k4z;
    rhs(X, Z, k1x, k1z);
    rhs(X + 0.5 * dt * k1x, Z + 0.5 * dt * k1z, k2x, k2z);
    rhs(X + 0.5 * dt * k2x, Z + 0.5 * dt * k2z, k3x, k3z);
    rhs(X + dt * k3x, Z + dt * k3z, k4x, k4z);
    X += dt / 6.0 * (k1x + 2 * k2x + 2 * k3x + k4x);
    Z += dt / 6.0 * (k1z + 2 * k2z + 2 * k3z + k4z);
    const Vec2 s = *m.virtualFromGround(GroundPoint{X, Z});
    const Vec2 e{s.x - t.x, s.y - t.y};
    const double time = i * dt;
    r.max_dev_x = std::max(r.max_dev_x, std::abs(e.x - r.e0.x * std::exp(-lam_x * time)));
    r.max_dev_y = std::max(r.max_dev_y, std::abs(e.y - r.e0.y * std::exp(-lam_y * time)));
    r.e_end = e;
  }
  return r;
}

TEST(IbvsDecay, ScalarGainDecaysExactlyAsEquation8) {
  IbvsConfig cfg;
  cfg.lambda_v = 1.0;
  cfg.lambda_w = 1.0;
  const IbvsController c = nominalIbvs(cfg);
  for (auto [X0, Z0] : {std::pair{0.5, 2.0}, std::pair{-0.4, 0.9}, std::pair{0.2, 3.0}}) {
    const DecayRun r = runDecay(c, X0, Z0, 1.0, 1.0, 6.0);
    const double scale = std::abs(r.e0.x) + std::abs(r.e0.y);
    EXPECT_LT(r.max_dev_x, 1e-6 * scale) << X0 << "," << Z0;
    EXPECT_LT(r.max_dev_y, 1e-6 * scale) << X0 << "," << Z0;
  }
}

TEST(IbvsDecay, DiagonalGainDecaysPerComponentOnlyOnTheCentreLine) {
  const IbvsController c = nominalIbvs();  // Lambda = diag(0.6, 1.8)
  const double zs = c.model().targetGround().z_m;
  // On x' = 0 the matrix J Lambda J^-1 is diag(lambda_w, lambda_v): e'_y decays as exp(-0.6 t)
  // (v drives y'), e'_x as exp(-1.8 t) (w drives x'). Note the swap of roles.
  const DecayRun axial = runDecay(c, 0.0, 2.5, 1.8, 0.6, 8.0);
  EXPECT_LT(axial.max_dev_y, 1e-6 * std::abs(axial.e0.y));
  EXPECT_EQ(axial.max_dev_x, 0.0);
  // Off the centre line J varies along the path and couples the components: the per-component
  // exponentials no longer describe the decay, though the error still goes to zero.
  const DecayRun lateral = runDecay(c, 0.5, zs, 1.8, 0.6, 20.0);
  const DecayRun both = runDecay(c, 0.6, 2.5, 1.8, 0.6, 20.0);
  std::printf("decay, Lambda=diag(0.6,1.8): lateral start e'0=(%.1f, %.1f) px: max dev x %.2f px, y %.2f px; "
              "end (%.2e, %.2e)\n", lateral.e0.x, lateral.e0.y, lateral.max_dev_x, lateral.max_dev_y,
              lateral.e_end.x, lateral.e_end.y);
  std::printf("decay, Lambda=diag(0.6,1.8): mixed start e'0=(%.1f, %.1f) px: max dev x %.2f px, y %.2f px; "
              "end (%.2e, %.2e)\n", both.e0.x, both.e0.y, both.max_dev_x, both.max_dev_y, both.e_end.x, both.e_end.y);
  EXPECT_GT(lateral.max_dev_y, 1.0);  // y' is disturbed although it started at its goal
  EXPECT_GT(both.max_dev_x + both.max_dev_y, 0.02 * (std::abs(both.e0.x) + std::abs(both.e0.y)));
  EXPECT_LT(std::abs(lateral.e_end.x) + std::abs(lateral.e_end.y), 0.05);
  EXPECT_LT(std::abs(both.e_end.x) + std::abs(both.e_end.y), 0.05);
}

TEST(IbvsDecay, PointwiseEigenvaluesAreTheGains) {
  // J Lambda J^-1 is similar to Lambda: trace = 0.6 + 1.8, det = 0.6 * 1.8 at every s'.
  const double f = 500.0, H = 0.35;
  for (double x = -300.0; x <= 300.0; x += 60.0) {
    for (double y = 20.0; y <= 300.0; y += 40.0) {
      const Mat2 J = imageJacobian(Vec2{x, y}, f, H);
      const Mat2 L{0.6, 0.0, 0.0, 1.8};
      const Mat2 A = J * L * imageJacobianInverse(Vec2{x, y}, f, H);
      EXPECT_NEAR(A.a11 + A.a22, 2.4, 1e-9);
      EXPECT_NEAR(A.det(), 1.08, 1e-9);
      if (x != 0.0) {
        EXPECT_GT(std::abs(A.a12) + std::abs(A.a21), 1e-6);  // coupled off the centre line
      }
    }
  }
}

// ---- Closed-loop convergence with limits, from varied initial offsets ----------------------
TEST(IbvsClosedLoop, ConvergesFromVariedInitialOffsets) {
  const CameraModel truth = fftest::nominalCamera();
  const IbvsController c = nominalIbvs();
  const double z_goal = truth.targetGround().z_m;
  int runs = 0;
  for (double z0 = 0.9; z0 <= 3.01; z0 += 0.3) {
    for (double xf = -0.8; xf <= 0.81; xf += 0.2) {
      // Lateral offset as a fraction of what the camera sees at that distance.
      const double half_width_m = (z0 - 0.2) * 320.0 / 500.0 * 0.8;
      const double x0 = xf * half_width_m;
      LimitsConfig pinned; pinned.v_max_mps = 0.9; pinned.brake_decel_mps2 = 0.3;
      Limiter lim = *Limiter::create(pinned);
      fftest::SimConfig sc;
      sc.duration_s = 40.0;
      // World: robot at the origin facing +x; the feet at (z0 ahead, x0 to the right).
      const auto r = fftest::runClosedLoop(truth, c, &lim, z0, -x0, sc);
      ASSERT_FALSE(r.lost) << "z0=" << z0 << " x0=" << x0 << " lost at t=" << r.t_end_s;
      if (z0 >= z_goal) {
        EXPECT_NEAR(r.final_rel.z_m, z_goal, 0.01) << "z0=" << z0 << " x0=" << x0;
        EXPECT_NEAR(r.final_rel.x_m, 0.0, 0.01) << "z0=" << z0 << " x0=" << x0;
      } else {
        // Nearer than the goal: reversing is blocked, so only the bearing converges.
        EXPECT_NEAR(r.final_bearing_rad, 0.0, 0.01) << "z0=" << z0 << " x0=" << x0;
      }
      EXPECT_LE(r.max_v_mps, 0.9 + 1e-12);
      EXPECT_LE(r.max_abs_w_radps, 1.5 + 1e-12);
      ++runs;
    }
  }
  EXPECT_EQ(runs, 8 * 9);
}

TEST(IbvsClosedLoop, ConvergesBackwardsWhenReversingIsAllowed) {
  const CameraModel truth = fftest::nominalCamera();
  const IbvsController c = nominalIbvs();
  LimitsConfig lc;
  lc.allow_reverse = true;
  lc.d_stop_m = 0.0;
  lc.d_resume_m = 0.0;
  Limiter lim = *Limiter::create(lc);
  fftest::SimConfig sc;
  const auto r = fftest::runClosedLoop(truth, c, &lim, 0.8, 0.1, sc);
  ASSERT_FALSE(r.lost);
  EXPECT_NEAR(r.final_rel.z_m, truth.targetGround().z_m, 0.01);
  EXPECT_NEAR(r.final_rel.x_m, 0.0, 0.01);
}

}  // namespace
