// footfollow-tool simulate: one simulated following run (the main job). The robot's own program
// stack (platform::FollowStack: vision step, control loop, supervisor, ARCOS link) against the
// simulated devices (world camera and light sensor, fake Pioneer on a pty), under a simulated
// clock, with the robot's configuration (platform/config/robot.toml + sim-robot.toml by default).
// Deterministic for its configuration and seed. Writes run.csv, plots, overlay frames and
// summary.{txt,json} to --out (sim_report.hpp).
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>

#include "sim_options.hpp"
#include "sim_report.hpp"
#include "tool_command.hpp"

namespace ff::tool {
namespace {

void usage() {
  std::printf(
      "usage: footfollow-tool simulate --out DIR [options]\n"
      "  one simulated following run of the robot's program (deterministic for its configuration and seed)\n"
      "%s"
      "  --overlay-at T,T,...  overlay frames at these simulated times (default: 6 moments over the run)\n"
      "  --stop-on-failure     end the run when following fails\n"
      "  --quiet               no progress lines\n",
      simOptionsHelp());
}

bool parseTimes(const char* v, std::vector<double>& out) {
  while (*v != '\0') {
    char* end = nullptr;
    const double t = std::strtod(v, &end);
    if (end == v || !std::isfinite(t) || t < 0.0 || (*end != ',' && *end != '\0')) return false;
    out.push_back(t);
    v = *end == ',' ? end + 1 : end;
  }
  return true;
}

// 0 to go on, else the exit code.
int parse(int argc, char** argv, SimOptions& so, SimRunOptions& o) {
  for (int i = 1; i < argc; ++i) {
    const char* a = argv[i];
    std::string err;
    if (takeSimOption(argc, argv, i, so, err)) {
      if (!err.empty()) { std::fprintf(stderr, "simulate: %s\n", err.c_str()); return 2; }
      continue;
    }
    const bool hasValue = i + 1 < argc;
    if (!std::strcmp(a, "--help") || !std::strcmp(a, "-h")) { usage(); return -1; }
    else if (!std::strcmp(a, "--out") && hasValue) o.outDir = argv[++i];
    else if (!std::strcmp(a, "--overlay-at") && hasValue) {
      if (!parseTimes(argv[++i], o.overlayTimes)) { std::fprintf(stderr, "simulate: --overlay-at wants times in s, e.g. 12.5,20\n"); return 2; }
    } else if (!std::strcmp(a, "--stop-on-failure")) o.cfg.stop_on_failure = true;
    else if (!std::strcmp(a, "--quiet")) o.progress = false;
    else { std::fprintf(stderr, "simulate: unknown option '%s' (or it needs a value)\n", a); usage(); return 2; }
  }
  if (o.outDir.empty()) { std::fprintf(stderr, "simulate: --out DIR is required\n"); usage(); return 2; }
  return 0;
}

int run(int argc, char** argv) {
  SimOptions so;
  SimRunOptions o;
  if (const int rc = parse(argc, argv, so, o); rc != 0) return rc < 0 ? 0 : rc;
  auto cfg = simConfig(so);
  if (!cfg) { std::fprintf(stderr, "simulate: config error: %s\n", cfg.error().message.c_str()); return 2; }
  o.cfg.program = *cfg;
  o.configFiles = so.configs.empty() ? defaultSimConfigs() : so.configs;
  std::error_code ec;
  std::filesystem::create_directories(o.outDir, ec);
  if (ec) { std::fprintf(stderr, "simulate: cannot create %s: %s\n", o.outDir.c_str(), ec.message().c_str()); return 1; }
  std::printf("simulate: method %s, seed %lld, profile %s -> %s\n", methodTag(o.cfg.program.firmware.tracker.method),
              static_cast<long long>(o.cfg.program.sim.seed), o.cfg.program.sim.light_profile.c_str(), o.outDir.c_str());
  const SimRunOutcome r = runSimulation(o);
  if (!r.error.empty()) std::fprintf(stderr, "simulate: %s\n", r.error.c_str());
  std::ifstream txt(o.outDir + "/summary.txt");
  std::string line;
  while (std::getline(txt, line)) std::printf("%s\n", line.c_str());
  return r.ok ? 0 : 1;
}

}  // namespace
}  // namespace ff::tool

FF_TOOL_COMMAND(simulate, "simulate", "one simulated run of the robot's program against the simulated world (the main job)", ff::tool::run)
