// motor.transport = "can" end to end in the program: with sim.enabled the program runs fake
// CiA 402 wheel drives on a socketpair inside itself, talks to them through the real Cia402Link
// (NMT, the 402 state machine, RPDO velocity targets, TPDO feedback) and renders the simulated
// camera from the drives' odometry. Bring-up mode (sim.step = "constant") for a --duration: the
// CSV must show the constant command sent and the speed measured from the drives' TPDOs reaching
// it, and the program must shut down by itself, cleanly, with a zero command last.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <string>

#include "platform/program_harness.hpp"

namespace {

using namespace std::chrono_literals;
using namespace fftest::program;

constexpr double kConstantV_mps = 0.2;

std::string writeCanConfig(const std::string& tag) {
  const std::string path = ::testing::TempDir() + "ff_prog_" + tag + ".toml";
  ::unlink(csvPath(tag).c_str());  // only this run's log is read back
  std::ofstream f(path);
  f << "[camera]\nbackend = \"sim\"\nwidth_px = 160\nheight_px = 120\ncx_px = 79.5\ncy_px = 59.5\nf_px = 138.6\n"
    << "[motor]\ntransport = \"can\"\n"
    << "[light]\nbackend = \"sim\"\n"
    // About the CAN wiring, not the timing (a loaded machine may refuse SCHED_FIFO).
    << "[can]\nheartbeat_timeout_ms = 2000\n"
    << timingKeys(Timing::kLoose)
    << "[log]\ncsv_path = \"" << csvPath(tag) << "\"\n"
    << "[sim]\nenabled = true\nstep = \"constant\"\nconstant_v_mps = " << kConstantV_mps << "\n";
  return path;
}

double num(const std::string& s) { return std::strtod(s.c_str(), nullptr); }

TEST(ProgramCan, FakeCia402DrivesEndToEnd) {
  if (!programBuilt()) GTEST_SKIP() << "footfollow not built at " << programPath();
  Child c = spawn({"--config", writeCanConfig("can"), "--duration", "4"}, "can");
  const int rc = waitExit(c, 60s);
  const std::string err = slurp(c.err_path);
  ASSERT_EQ(rc, 0) << err;
  EXPECT_NE(err.find("bring-up mode"), std::string::npos) << err;
  EXPECT_NE(err.find("shut down after"), std::string::npos) << err;
  EXPECT_NE(err.find("stop reason shutdown"), std::string::npos) << "stopped before the end of the run\n" << err;

  const Csv log = readCsv(csvPath("can"));
  const int kind = log.col("kind"), v_cmd = log.col("v_cmd_mps"), v_meas = log.col("v_meas_mps"),
            stopped = log.col("stopped");
  ASSERT_TRUE(kind >= 0 && v_cmd >= 0 && v_meas >= 0 && stopped >= 0) << "CSV columns missing";
  std::size_t ticks = 0, commanding = 0, at_speed = 0;
  double v_max = 0.0;
  for (const auto& r : log.rows) {
    if (r[kind] != "tick") continue;
    ++ticks;
    if (std::fabs(num(r[v_cmd]) - kConstantV_mps) < 1e-3 && r[stopped] == "0") ++commanding;
    const double v = num(r[v_meas]);
    v_max = std::fmax(v_max, v);
    if (std::fabs(v - kConstantV_mps) < 0.02) ++at_speed;
  }
  std::printf("[program can] %zu ticks, %zu commanding %.2f m/s, %zu with the drives at speed (max %.3f m/s)\n", ticks,
              commanding, kConstantV_mps, at_speed, v_max);
  ASSERT_GT(ticks, 20u) << err;  // 10 Hz for 4 s
  EXPECT_GT(commanding, ticks / 2) << "the constant command was not sent for most of the run";
  // The drives report the speed they were sent (TPDO velocity actual) for a good part of the run.
  EXPECT_GT(at_speed, ticks / 4) << "measured speed never settled at the command; max " << v_max;
  EXPECT_LT(v_max, kConstantV_mps + 0.05);
  // The last record is the shutdown, with a zero command.
  ASSERT_FALSE(log.rows.empty());
  EXPECT_EQ(log.rows.back()[kind], "shutdown");
  EXPECT_EQ(num(log.rows.back()[v_cmd]), 0.0);
}

}  // namespace
