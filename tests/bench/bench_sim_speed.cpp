// bench_sim_speed: how much faster than real time the simulated run of the robot's program goes.
// A standard run: seed 1, the paper's light profile, H', 20 simulated seconds (background,
// acquisition, following), the whole program (vision step, 50 Hz control loop, supervisor,
// ArcosLink over a pty) against the simulated devices (world camera, light sensor, fake Pioneer)
// in lock-step simulated time, with the default configuration. Prints simulated s / wall s and
// simulated s / CPU s (the process is single-threaded, so CPU time is one core's time even on a
// loaded machine), with the wall time of the vision step, for 1 ray per pixel and per 2x2.
// Peer: real time (ratio 1). Goal: >= 10x on one core. Not a test.
// Usage: bench_sim_speed [simulated s = 20] [reps = 1]; with reps > 1 each mode is run reps times
// and the run with the least CPU time is printed (the machine is shared; that run is the least
// disturbed one), followed by the median sim/CPU.
#include <time.h>

#include <cstdio>
#include <cstdlib>
#include <string>

#include "footfollow/platform/sim/sim_run.hpp"

namespace {
double clockS(clockid_t id) {
  timespec ts{};
  ::clock_gettime(id, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}
}  // namespace

int main(int argc, char** argv) {
  using namespace ff::platform::sim;
  const double duration = argc > 1 ? std::atof(argv[1]) : 20.0;
  int reps = argc > 2 ? std::atoi(argv[2]) : 1;
  reps = reps < 1 ? 1 : (reps > 15 ? 15 : reps);
  std::printf("bench_sim_speed: standard run (seed 1, paper profile, H'), %.0f simulated s\n", duration);
  std::printf("%-7s %8s %8s %8s %10s %10s %9s\n", "rays", "sim_s", "wall_s", "cpu_s", "sim/wall", "sim/cpu", "vision_s");
  for (int block : {1, 2}) {
    struct Run {
      double wall = 0.0, cpu = 0.0;
      RunSummary r{};
    };
    Run best{}, all[15];
    for (int k = 0; k < reps; ++k) {
      SimRunConfig c;
      c.program.sim.seed = 1;
      c.program.sim.duration_s = duration;
      c.program.sim.geometry_block_px = block;
      std::string why;
      const double w0 = clockS(CLOCK_MONOTONIC), c0 = clockS(CLOCK_PROCESS_CPUTIME_ID);
      auto s = SimRun::create(c, &why);
      if (!s) {
        std::fprintf(stderr, "bench_sim_speed: %s\n", why.c_str());
        return 1;
      }
      while (!(*s)->done()) {
        if (!(*s)->step()) {
          std::fprintf(stderr, "bench_sim_speed: step failed\n");
          return 1;
        }
      }
      Run run;
      run.wall = clockS(CLOCK_MONOTONIC) - w0;
      run.cpu = clockS(CLOCK_PROCESS_CPUTIME_ID) - c0;
      run.r = (*s)->summary();
      all[k] = run;
      if (k == 0 || run.cpu < best.cpu) best = run;
    }
    const RunSummary& r = best.r;
    double ratios[15];
    for (int k = 0; k < reps; ++k) ratios[k] = all[k].r.simulated_s / all[k].cpu;
    for (int i = 1; i < reps; ++i)
      for (int j = i; j > 0 && ratios[j] < ratios[j - 1]; --j) { const double t = ratios[j]; ratios[j] = ratios[j - 1]; ratios[j - 1] = t; }
    std::printf("%-7s %8.1f %8.2f %8.2f %9.2fx %9.2fx %9.2f", block == 1 ? "1/px" : "1/2x2", r.simulated_s, best.wall, best.cpu,
                r.simulated_s / best.wall, r.simulated_s / best.cpu, r.visionWall_s);
    if (reps > 1) std::printf("   (median sim/cpu of %d: %.2fx)", reps, ratios[reps / 2]);
    std::printf("\n");
  }
  std::printf("(wall includes create/handshake; vision_s is wall time in the vision step (the world renders in it); sim/cpu is the one-core figure)\n");
  return 0;
}
