// footfollow-tool render: writes PNG frames of the simulated corridor world (hal/sim/world) as the
// robot's camera sees them, for inspection. The robot either stands at a given pose or (default)
// trails the person at --follow metres, as a following robot would. Auto exposure and white
// balance run for --warmup frames at 30 fps before each saved frame, so the exposure is settled.
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <optional>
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

struct RenderOptions {
  std::string outDir;
  std::vector<double> times{3.0, 8.0, 14.0, 20.0};
  double lux = -1.0, flicker = 0.0, cct = 4000.0, follow = 1.35;
  std::vector<double> ramp, pose, manual;
  bool distractors = false, labels = false, truth = false;
  int block = 1, width = 640, warmup = 45;
  unsigned long long seed = 1;
};

// Reads the command line into o. The exit code if the command ends here (--help, a bad or
// missing option), else nothing. An option without its value exits at once with 2.
[[nodiscard]] std::optional<int> parseArgs(int argc, char** argv, RenderOptions& o) {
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
    else if (!std::strcmp(a, "--out")) o.outDir = need(a);
    else if (!std::strcmp(a, "--t")) { if (!parseList(need(a), o.times)) { std::fprintf(stderr, "render: bad --t\n"); return 2; } }
    else if (!std::strcmp(a, "--lux")) o.lux = std::atof(need(a));
    else if (!std::strcmp(a, "--ramp")) { if (!parseList(need(a), o.ramp) || o.ramp.size() != 4) { std::fprintf(stderr, "render: --ramp needs A,B,T0,T1\n"); return 2; } }
    else if (!std::strcmp(a, "--flicker")) o.flicker = std::atof(need(a));
    else if (!std::strcmp(a, "--cct")) o.cct = std::atof(need(a));
    else if (!std::strcmp(a, "--pose")) { if (!parseList(need(a), o.pose) || o.pose.size() != 3) { std::fprintf(stderr, "render: --pose needs X,Y,TH\n"); return 2; } }
    else if (!std::strcmp(a, "--follow")) o.follow = std::atof(need(a));
    else if (!std::strcmp(a, "--distractors")) o.distractors = true;
    else if (!std::strcmp(a, "--block")) o.block = std::atoi(need(a));
    else if (!std::strcmp(a, "--width")) o.width = std::atoi(need(a));
    else if (!std::strcmp(a, "--warmup")) o.warmup = std::atoi(need(a));
    else if (!std::strcmp(a, "--seed")) o.seed = std::strtoull(need(a), nullptr, 10);
    else if (!std::strcmp(a, "--manual")) { if (!parseList(need(a), o.manual) || o.manual.size() != 2) { std::fprintf(stderr, "render: --manual needs MS,GAIN\n"); return 2; } }
    else if (!std::strcmp(a, "--labels")) o.labels = true;
    else if (!std::strcmp(a, "--truth")) o.truth = true;
    else { std::fprintf(stderr, "render: unknown option '%s'\n", a); usage(); return 2; }
  }
  if (o.outDir.empty()) { std::fprintf(stderr, "render: --out DIR is required\n"); usage(); return 2; }
  if (o.width < 64 || o.width > 640 || o.width % 8 != 0) { std::fprintf(stderr, "render: --width must be a multiple of 8 in [64, 640]\n"); return 2; }
  if (o.warmup < 0 || o.warmup > 10000) { std::fprintf(stderr, "render: --warmup out of range\n"); return 2; }
  return std::nullopt;
}

// The corridor world with the light the options ask for.
[[nodiscard]] WorldConfig worldConfigFor(const RenderOptions& o) {
  WorldConfig wc = defaultWorldConfig();
  if (o.lux >= 0.0) { wc.light.profile = LuxProfile::kConstant; wc.light.litLux = o.lux; }
  if (!o.ramp.empty()) {
    wc.light.profile = LuxProfile::kTimeRamp;
    wc.light.litLux = o.ramp[0]; wc.light.darkLux = o.ramp[1]; wc.light.t0_s = o.ramp[2]; wc.light.t1_s = o.ramp[3];
  }
  wc.light.flickerDepth = o.flicker;
  wc.light.cct_K = o.cct;
  if (o.distractors) addDistractors(wc);
  return wc;
}

// The camera at --width (intrinsics scaled from 640 px wide), noise seed, ray grid and exposure.
[[nodiscard]] RenderConfig renderConfigFor(const RenderOptions& o) {
  RenderConfig rc;
  const double scale = o.width / 640.0;
  rc.camera.f_px *= scale;
  rc.camera.cx_px = (rc.camera.cx_px + 0.5) * scale - 0.5;
  rc.camera.cy_px = (rc.camera.cy_px + 0.5) * scale - 0.5;
  rc.sensor.width_px = o.width;
  rc.sensor.height_px = o.width * 3 / 4;
  rc.sensor.seed = o.seed;
  rc.geometryBlock_px = o.block;
  if (!o.manual.empty()) { rc.sensor.autoExposure = false; rc.sensor.exposure_ms = o.manual[0]; rc.sensor.gain = o.manual[1]; }
  return rc;
}

// The robot's pose at t: the fixed --pose, or trailing the person by --follow metres.
[[nodiscard]] Pose2 robotAt(const RenderOptions& o, const World& world, double t) {
  if (o.pose.size() == 3) return Pose2{o.pose[0], o.pose[1], o.pose[2]};
  const Pose2 b = world.person(0).poseAt(t).body.pose;
  return Pose2{b.x_m - o.follow * ff::detmath::cos(b.theta_rad), b.y_m - o.follow * ff::detmath::sin(b.theta_rad),
               b.theta_rad};
}

// Writes the frame rendered for t as NAME.png (and NAME_truth.png, NAME_labels.png if asked) and
// prints its CSV row.
void writeShot(const RenderOptions& o, const WorldRenderer& r, const RenderedFrame& f, double t) {
  char name[256];
  std::snprintf(name, sizeof name, "%s/frame_t%06.2f", o.outDir.c_str(), t);
  const cv::Mat yuyv(f.yuyv.height_px, f.yuyv.width_px, CV_8UC2, const_cast<std::uint8_t*>(f.yuyv.data), f.yuyv.stride_bytes);
  cv::Mat bgr;
  cv::cvtColor(yuyv, bgr, cv::COLOR_YUV2BGR_YUYV);  // what a V4L2 client would decode
  cv::imwrite(std::string(name) + ".png", bgr);
  if (o.truth) {
    cv::Mat ov = bgr.clone();
    for (const FootPx& fp : f.feetPx) {
      if (!fp.inView) continue;
      cv::drawMarker(ov, cv::Point(static_cast<int>(fp.lowest_px.x_px + 0.5f), static_cast<int>(fp.lowest_px.y_px + 0.5f)),
                     cv::Scalar(0, 255, 0), cv::MARKER_CROSS, 12, 1);
    }
    cv::imwrite(std::string(name) + "_truth.png", ov);
  }
  if (o.labels) {
    const cv::Mat lab(r.height(), r.width(), CV_8UC1, const_cast<std::uint8_t*>(r.labels()));
    cv::Mat vis;
    lab.convertTo(vis, CV_8UC1, 10.0);
    cv::imwrite(std::string(name) + "_labels.png", vis);
  }
  std::printf("%.3f,%.2f,%.2f,%.3f,%.4f,%.3f,%.3f,%.1f,%.1f,%.1f,%.1f,%s.png\n", t, f.illuminance_lx, f.exposure.exposure_ms,
              f.exposure.gain, f.exposure.meanSignal, f.exposure.wbGains[0], f.exposure.wbGains[2], f.feetPx[0].lowest_px.x_px,
              f.feetPx[0].lowest_px.y_px, f.feetPx[1].lowest_px.x_px, f.feetPx[1].lowest_px.y_px, name);
}

int run(int argc, char** argv) {
  RenderOptions o;
  if (const std::optional<int> rc = parseArgs(argc, argv, o)) return *rc;
  const char* why = nullptr;
  const WorldConfig wc = worldConfigFor(o);
  auto world = World::create(wc, &why);
  if (!world) { std::fprintf(stderr, "render: %s\n", why ? why : "bad world config"); return 2; }
  const RenderConfig rc = renderConfigFor(o);
  auto renderer = WorldRenderer::create(*world, rc, &why);
  if (!renderer) { std::fprintf(stderr, "render: %s\n", why ? why : "bad camera config"); return 2; }
  WorldRenderer& r = **renderer;
  std::error_code ec;
  std::filesystem::create_directories(o.outDir, ec);
  if (ec) { std::fprintf(stderr, "render: cannot create %s: %s\n", o.outDir.c_str(), ec.message().c_str()); return 1; }

  const double dt = 1.0 / rc.sensor.fps;
  std::printf("t_s,lux,exposure_ms,gain,mean_signal,wb_r,wb_b,left_lowest_x,left_lowest_y,right_lowest_x,right_lowest_y,file\n");
  for (double t : o.times) {
    r.reset();
    RenderedFrame f;
    // Auto exposure and white balance settle over the warm-up frames before the one saved.
    for (int k = o.warmup; k >= 0; --k) {
      const double tk = t - k * dt;
      f = r.render(robotAt(o, *world, tk), tk);
    }
    writeShot(o, r, f, t);
  }
  return 0;
}

}  // namespace

FF_TOOL_COMMAND(render, "render", "write PNG frames of the simulated corridor world (camera model, low light)", run)
