// footfollow-tool render: writes PNG frames of the simulated corridor world (hal/sim/world) as the
// robot's camera sees them, for inspection. The robot either stands at a given pose or (default)
// trails the person at --follow metres, as a following robot would. Auto exposure and white
// balance run for --warmup frames at 30 fps before each saved frame, so the exposure is settled.
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "footfollow/hal/sim/world/renderer.hpp"
#include "tool_command.hpp"

namespace {
using namespace ff::hal::world;

void usage() {
  std::printf(
      "usage: footfollow-tool render --out DIR [options]\n"
      "  --t S[,S...]      times to render (s, default 3,8,14,20)\n"
      "  --lux L           constant illuminance instead of the Fig. 7 corridor profile\n"
      "  --ramp A,B,T0,T1  time ramp A lx -> B lx between T0 and T1 s\n"
      "  --flicker DEPTH   100 Hz flicker depth [0,1]\n"
      "  --cct K           illuminant colour temperature (default 4000)\n"
      "  --pose X,Y,TH     fixed robot pose (m, m, rad); default: trail the person\n"
      "  --follow D        trailing distance, axle to the person's body (m, default 1.35)\n"
      "  --distractors     add a second person and floor markings\n"
      "  --block N         1: a ray per pixel (default), 2: a ray per 2x2 block\n"
      "  --width W         image width (height = 3/4 W, intrinsics scaled; default 640)\n"
      "  --warmup N        frames of auto exposure before each saved frame (default 45)\n"
      "  --seed N          noise seed (default 1)\n"
      "  --manual MS,GAIN  fixed exposure (ms) and gain instead of auto exposure\n"
      "  --labels          also write the label map\n"
      "  --truth           draw the true lowest points of the feet on a copy\n");
}

bool parseList(const char* s, std::vector<double>& out) {
  out.clear();
  std::string str(s);
  std::size_t p = 0;
  while (p <= str.size()) {
    const std::size_t q = str.find(',', p);
    const std::string tok = str.substr(p, q == std::string::npos ? std::string::npos : q - p);
    char* end = nullptr;
    const double v = std::strtod(tok.c_str(), &end);
    if (tok.empty() || end == tok.c_str() || *end != '\0') return false;
    out.push_back(v);
    if (q == std::string::npos) break;
    p = q + 1;
  }
  return true;
}

int run(int argc, char** argv) {
  std::string outDir;
  std::vector<double> times{3.0, 8.0, 14.0, 20.0};
  double lux = -1.0, flicker = 0.0, cct = 4000.0, follow = 1.35;
  std::vector<double> ramp, pose, manual;
  bool distractors = false, labels = false, truth = false;
  int block = 1, width = 640, warmup = 45;
  unsigned long long seed = 1;
  for (int i = 1; i < argc; ++i) {
    const char* a = argv[i];
    const auto need = [&](const char* name) -> const char* {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "render: %s needs a value\n", name);
        std::exit(2);
      }
      return argv[++i];
    };
    if (!std::strcmp(a, "--help") || !std::strcmp(a, "-h")) { usage(); return 0; }
    else if (!std::strcmp(a, "--out")) outDir = need(a);
    else if (!std::strcmp(a, "--t")) { if (!parseList(need(a), times)) { std::fprintf(stderr, "render: bad --t\n"); return 2; } }
    else if (!std::strcmp(a, "--lux")) lux = std::atof(need(a));
    else if (!std::strcmp(a, "--ramp")) { if (!parseList(need(a), ramp) || ramp.size() != 4) { std::fprintf(stderr, "render: --ramp needs A,B,T0,T1\n"); return 2; } }
    else if (!std::strcmp(a, "--flicker")) flicker = std::atof(need(a));
    else if (!std::strcmp(a, "--cct")) cct = std::atof(need(a));
    else if (!std::strcmp(a, "--pose")) { if (!parseList(need(a), pose) || pose.size() != 3) { std::fprintf(stderr, "render: --pose needs X,Y,TH\n"); return 2; } }
    else if (!std::strcmp(a, "--follow")) follow = std::atof(need(a));
    else if (!std::strcmp(a, "--distractors")) distractors = true;
    else if (!std::strcmp(a, "--block")) block = std::atoi(need(a));
    else if (!std::strcmp(a, "--width")) width = std::atoi(need(a));
    else if (!std::strcmp(a, "--warmup")) warmup = std::atoi(need(a));
    else if (!std::strcmp(a, "--seed")) seed = std::strtoull(need(a), nullptr, 10);
    else if (!std::strcmp(a, "--manual")) { if (!parseList(need(a), manual) || manual.size() != 2) { std::fprintf(stderr, "render: --manual needs MS,GAIN\n"); return 2; } }
    else if (!std::strcmp(a, "--labels")) labels = true;
    else if (!std::strcmp(a, "--truth")) truth = true;
    else { std::fprintf(stderr, "render: unknown option '%s'\n", a); usage(); return 2; }
  }
  if (outDir.empty()) { std::fprintf(stderr, "render: --out DIR is required\n"); usage(); return 2; }
  if (width < 64 || width > 640 || width % 8 != 0) { std::fprintf(stderr, "render: --width must be a multiple of 8 in [64, 640]\n"); return 2; }
  if (warmup < 0 || warmup > 10000) { std::fprintf(stderr, "render: --warmup out of range\n"); return 2; }

  WorldConfig wc = defaultWorldConfig();
  if (lux >= 0.0) { wc.light.profile = LuxProfile::kConstant; wc.light.litLux = lux; }
  if (!ramp.empty()) {
    wc.light.profile = LuxProfile::kTimeRamp;
    wc.light.litLux = ramp[0]; wc.light.darkLux = ramp[1]; wc.light.t0_s = ramp[2]; wc.light.t1_s = ramp[3];
  }
  wc.light.flickerDepth = flicker;
  wc.light.cct_K = cct;
  if (distractors) addDistractors(wc);
  const char* why = nullptr;
  auto world = World::create(wc, &why);
  if (!world) { std::fprintf(stderr, "render: %s\n", why ? why : "bad world config"); return 2; }
  RenderConfig rc;
  const double scale = width / 640.0;
  rc.camera.f_px *= scale;
  rc.camera.cx_px = (rc.camera.cx_px + 0.5) * scale - 0.5;
  rc.camera.cy_px = (rc.camera.cy_px + 0.5) * scale - 0.5;
  rc.sensor.width_px = width;
  rc.sensor.height_px = width * 3 / 4;
  rc.sensor.seed = seed;
  rc.geometryBlock_px = block;
  if (!manual.empty()) { rc.sensor.autoExposure = false; rc.sensor.exposure_ms = manual[0]; rc.sensor.gain = manual[1]; }
  auto renderer = WorldRenderer::create(*world, rc, &why);
  if (!renderer) { std::fprintf(stderr, "render: %s\n", why ? why : "bad camera config"); return 2; }
  WorldRenderer& r = **renderer;
  std::error_code ec;
  std::filesystem::create_directories(outDir, ec);
  if (ec) { std::fprintf(stderr, "render: cannot create %s: %s\n", outDir.c_str(), ec.message().c_str()); return 1; }

  const auto robotAt = [&](double t) {
    if (pose.size() == 3) return Pose2{pose[0], pose[1], pose[2]};
    const Pose2 b = world->person(0).poseAt(t).body.pose;
    return Pose2{b.x_m - follow * ff::detmath::cos(b.theta_rad), b.y_m - follow * ff::detmath::sin(b.theta_rad), b.theta_rad};
  };
  const double dt = 1.0 / rc.sensor.fps;
  std::printf("t_s,lux,exposure_ms,gain,mean_signal,wb_r,wb_b,left_lowest_x,left_lowest_y,right_lowest_x,right_lowest_y,file\n");
  for (double t : times) {
    r.reset();
    RenderedFrame f;
    for (int k = warmup; k >= 0; --k) {
      const double tk = t - k * dt;
      f = r.render(robotAt(tk), tk);
    }
    char name[256];
    std::snprintf(name, sizeof name, "%s/frame_t%06.2f", outDir.c_str(), t);
    const cv::Mat yuyv(f.yuyv.height_px, f.yuyv.width_px, CV_8UC2, const_cast<std::uint8_t*>(f.yuyv.data), f.yuyv.stride_bytes);
    cv::Mat bgr;
    cv::cvtColor(yuyv, bgr, cv::COLOR_YUV2BGR_YUYV);  // what a V4L2 client would decode
    cv::imwrite(std::string(name) + ".png", bgr);
    if (truth) {
      cv::Mat ov = bgr.clone();
      for (const FootPx& fp : f.feetPx) {
        if (!fp.inView) continue;
        cv::drawMarker(ov, cv::Point(static_cast<int>(fp.lowest_px.x_px + 0.5f), static_cast<int>(fp.lowest_px.y_px + 0.5f)),
                       cv::Scalar(0, 255, 0), cv::MARKER_CROSS, 12, 1);
      }
      cv::imwrite(std::string(name) + "_truth.png", ov);
    }
    if (labels) {
      const cv::Mat lab(r.height(), r.width(), CV_8UC1, const_cast<std::uint8_t*>(r.labels()));
      cv::Mat vis;
      lab.convertTo(vis, CV_8UC1, 10.0);
      cv::imwrite(std::string(name) + "_labels.png", vis);
    }
    std::printf("%.3f,%.2f,%.2f,%.3f,%.4f,%.3f,%.3f,%.1f,%.1f,%.1f,%.1f,%s.png\n", t, f.illuminance_lx, f.exposure.exposure_ms,
                f.exposure.gain, f.exposure.meanSignal, f.exposure.wbGains[0], f.exposure.wbGains[2], f.feetPx[0].lowest_px.x_px,
                f.feetPx[0].lowest_px.y_px, f.feetPx[1].lowest_px.x_px, f.feetPx[1].lowest_px.y_px, name);
  }
  return 0;
}

}  // namespace

FF_TOOL_COMMAND(render, "render", "write PNG frames of the simulated corridor world (camera model, low light)", run)
