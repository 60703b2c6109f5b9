// Kernel-in-the-loop helper: two CiA 402 drives (hal::sim::Cia402DriveFake, nodes 1 and 2, its
// own thread) on a raw SocketCAN socket, for the footfollow program to drive over vcan.
//   ff_kernel_fake_drives --interface vcan0 [--seconds S] [--expect-v-mps V] [--ready FILE]
//                         [--rt-priority P]
// Runs until S seconds (default 60) have passed or SIGTERM/SIGINT arrives, sampling the drives'
// status every 5 ms (peak target and actual velocity, whether the actual velocity reached a
// non-zero target), then prints FF-FIGURE lines. --ready: a file created once the drives are
// powered on (the guest script waits for it before starting footfollow). --rt-priority (default
// 90, 0 = leave the policy alone): SCHED_FIFO for the whole process, above footfollow's threads,
// because real drives are separate hardware: on the guest's one CPU, footfollow's SCHED_FIFO
// threads would otherwise starve the fake's heartbeats and TPDOs (the link then reports lost).
// With --expect-v-mps V it checks, and exits 1 if any fails: both drives got RPDOs and SYNCs;
// the peak target equals wheelCountsFromTwist(default DiffDriveGeometry, V, 0) within 1 %; the
// actual velocity reached that target; at the end the target is 0, the velocity 0 and the
// drive not Operation Enabled (the program's shutdown: quick stop, NMT pre-operational).
// Real time (LinuxClock); timing is reported, never judged. Host test code, not firmware.
#include <sched.h>
#include <signal.h>

#include <atomic>
#include <chrono>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <thread>

#include "footfollow/hal/cia402/diff_drive.hpp"
#include "footfollow/hal/linux/linux_clock.hpp"
#include "footfollow/hal/linux/socketcan_transport.hpp"
#include "footfollow/hal/sim/cia402_drive_fake.hpp"
#include "latency_summary.hpp"

namespace {

using ff::hal::cia402::DriveState;
using ff::hal::sim::Cia402DriveFakeStatus;

std::atomic<bool> g_stop{false};
void onSignal(int) { g_stop.store(true); }

struct Args {
  std::string interface;
  double seconds = 60.0;
  double expect_v_mps = std::nan("");
  std::string ready;
  int rt_priority = 90;
};

bool parseArgs(int argc, char** argv, Args& a) {
  for (int i = 1; i < argc; ++i) {
    const std::string s = argv[i];
    const bool has_value = i + 1 < argc;
    if (s == "--interface" && has_value) a.interface = argv[++i];
    else if (s == "--seconds" && has_value) a.seconds = std::atof(argv[++i]);
    else if (s == "--expect-v-mps" && has_value) a.expect_v_mps = std::atof(argv[++i]);
    else if (s == "--ready" && has_value) a.ready = argv[++i];
    else if (s == "--rt-priority" && has_value) a.rt_priority = std::atoi(argv[++i]);
    else if (s.rfind("--gtest", 0) == 0) continue;  // the harness passes gtest flags to every program
    else return false;
  }
  return !a.interface.empty() && a.seconds > 0.0;
}

// What the sampling saw of one drive.
struct DriveTrace {
  std::int32_t peak_target_cps = 0;    // largest |0x60FF| received, with its sign
  std::int32_t peak_velocity_cps = 0;  // largest |0x606C|, with its sign
  bool reached = false;                // velocity == a non-zero target at some sample
  double t_first_target_s = -1.0;      // first non-zero target, from the start
  double t_reached_s = -1.0;
  int enabled_samples = 0;             // samples in Operation Enabled
};

void sample(const Cia402DriveFakeStatus& st, double t_s, DriveTrace& tr) {
  if (std::abs(st.target_cps) > std::abs(tr.peak_target_cps)) tr.peak_target_cps = st.target_cps;
  if (std::abs(st.velocity_cps) > std::abs(tr.peak_velocity_cps)) tr.peak_velocity_cps = st.velocity_cps;
  if (st.target_cps != 0 && tr.t_first_target_s < 0) tr.t_first_target_s = t_s;
  if (st.target_cps != 0 && st.velocity_cps == st.target_cps && !tr.reached) {
    tr.reached = true;
    tr.t_reached_s = t_s;
  }
  if (st.state == DriveState::kOperationEnabled) ++tr.enabled_samples;
}

bool check(bool ok, const char* what, int drive) {
  if (!ok) std::printf("FAIL fake_drives: drive %d: %s\n", drive, what);
  return ok;
}

// The checks of the header; prints each failure.
bool judge(const Args& a, const Cia402DriveFakeStatus (&end)[2], const DriveTrace (&tr)[2]) {
  const ff::hal::cia402::WheelCounts want =
      ff::hal::cia402::wheelCountsFromTwist(ff::hal::cia402::DiffDriveGeometry{}, a.expect_v_mps, 0.0);
  const std::int32_t want_cps[2] = {want.left_cps, want.right_cps};
  bool ok = true;
  for (int i = 0; i < 2; ++i) {
    const double tol = std::abs(static_cast<double>(want_cps[i])) * 0.01 + 1.0;
    ok &= check(end[i].rpdos > 0, "no RPDO received", i);
    ok &= check(end[i].syncs > 0, "no SYNC received", i);
    ok &= check(std::abs(static_cast<double>(tr[i].peak_target_cps - want_cps[i])) <= tol, "peak target is not the commanded speed", i);
    ok &= check(tr[i].reached, "actual velocity never reached the target", i);
    ok &= check(end[i].target_cps == 0, "target not 0 after the shutdown", i);
    ok &= check(end[i].velocity_cps == 0, "velocity not 0 after the shutdown", i);
    ok &= check(end[i].state != DriveState::kOperationEnabled, "still Operation Enabled after the shutdown", i);
  }
  if (ok)
    std::printf("PASS fake_drives: commanded %.3f m/s = %d / %d counts/s reached, stopped and disabled at the end\n",
                a.expect_v_mps, want_cps[0], want_cps[1]);
  return ok;
}

void printFigures(const char* ifname, double run_s, const Cia402DriveFakeStatus (&end)[2], const DriveTrace (&tr)[2]) {
  for (int i = 0; i < 2; ++i) {
    std::printf(
        "FF-FIGURE can-program %s drive %d (node %d): peak target=%d cps, peak actual=%d cps, first target at %.2f s, "
        "actual reached target at %.2f s, rpdos=%u syncs=%u heartbeats=%u, samples enabled=%d\n",
        ifname, i, i + 1, tr[i].peak_target_cps, tr[i].peak_velocity_cps, tr[i].t_first_target_s, tr[i].t_reached_s,
        end[i].rpdos, end[i].syncs, end[i].heartbeats, tr[i].enabled_samples);
    std::printf("FF-FIGURE can-program %s drive %d at the end (%.1f s): target=%d cps actual=%d cps state=%s controlword=0x%04x nmt=%d\n",
                ifname, i, run_s, end[i].target_cps, end[i].velocity_cps, ff::hal::cia402::driveStateName(end[i].state),
                unsigned{end[i].last_controlword}, static_cast<int>(end[i].nmt));
  }
}

}  // namespace

int main(int argc, char** argv) {
  Args a;
  if (!parseArgs(argc, argv, a)) {
    std::fprintf(stderr,
                 "usage: ff_kernel_fake_drives --interface IF [--seconds S] [--expect-v-mps V] [--ready FILE] "
                 "[--rt-priority P]\n");
    return 2;
  }
  if (a.rt_priority > 0) {
    // Before start(): the drives' thread inherits the policy.
    sched_param sp{};
    sp.sched_priority = a.rt_priority;
    if (sched_setscheduler(0, SCHED_FIFO, &sp) != 0)
      std::printf("fake_drives: WARNING: SCHED_FIFO %d refused (%s); the drives may be starved\n", a.rt_priority,
                  std::strerror(errno));
  }
  struct sigaction sa{};
  sa.sa_handler = onSignal;
  sigaction(SIGTERM, &sa, nullptr);
  sigaction(SIGINT, &sa, nullptr);

  auto bus = ff::hal::FdCanTransport::openRaw(a.interface, {});
  if (!bus) {
    std::printf("FAIL fake_drives: cannot open raw CAN socket on %s: %s\n", a.interface.c_str(), ff::faultName(bus.error()));
    return 1;
  }
  ff::hal::LinuxClock clock;
  ff::hal::sim::Cia402DriveFake drives(*bus, clock, ff::hal::sim::Cia402DriveFakeConfig{});
  drives.start();
  if (!a.ready.empty()) {
    if (std::FILE* f = std::fopen(a.ready.c_str(), "w"); f != nullptr) std::fclose(f);
  }
  std::printf("fake_drives: nodes 1 and 2 on %s for up to %.0f s, scheduling %s\n", a.interface.c_str(), a.seconds,
              sched_getscheduler(0) == SCHED_FIFO ? "SCHED_FIFO" : "normal");
  std::fflush(stdout);

  DriveTrace tr[2];
  const std::int64_t t0_ns = ff::kernel_test::clockNs(CLOCK_MONOTONIC);
  double t_s = 0.0;
  while (!g_stop.load() && t_s < a.seconds) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
    t_s = static_cast<double>(ff::kernel_test::clockNs(CLOCK_MONOTONIC) - t0_ns) * 1e-9;
    for (int i = 0; i < 2; ++i) sample(drives.status(i), t_s, tr[i]);
  }
  // Let a quick stop in progress complete (the fake ramps at 4x its acceleration).
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  const Cia402DriveFakeStatus end[2] = {drives.status(0), drives.status(1)};
  drives.stop();
  printFigures(a.interface.c_str(), t_s, end, tr);
  if (std::isnan(a.expect_v_mps)) return 0;
  return judge(a, end, tr) ? 0 : 1;
}
