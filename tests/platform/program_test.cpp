// The real `footfollow` program against the fake Pioneer on a pty owned by this test process:
// a clean SIGTERM shutdown (zero velocity, ENABLE 0, CLOSE, exit 0), SIGKILL (the fake robot stops
// on its own watchdog: nothing else sends), and a bad config (exit 2, the key named, no traffic).
// The program runs in bring-up mode (sim.step = "constant": 0.2 m/s through every supervisor
// check) so the wheels are moving when it is stopped. Needs the footfollow binary built next to
// this test (build/<dir>/platform/footfollow); skipped otherwise.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>

#include "footfollow/hal/linux/linux_clock.hpp"
#include "footfollow/hal/sim/fake_pioneer.hpp"

namespace {

using namespace std::chrono_literals;

std::string programPath() {
  char buf[4096];
  const ssize_t n = ::readlink("/proc/self/exe", buf, sizeof buf - 1);
  if (n <= 0) return "";
  std::string exe(buf, static_cast<std::size_t>(n));
  exe = exe.substr(0, exe.rfind('/'));  // build/<dir>/tests
  return exe.substr(0, exe.rfind('/')) + "/platform/footfollow";
}

// Kills and reaps the child if a test ends early (a failed ASSERT must not leave a SCHED_FIFO
// footfollow running).
struct Child {
  pid_t pid = -1;
  std::string err_path;
  Child() = default;
  Child(const Child&) = delete;
  Child& operator=(const Child&) = delete;
  Child(Child&& o) noexcept : pid(o.pid), err_path(std::move(o.err_path)) { o.pid = -1; }
  ~Child() {
    if (pid > 0 && ::waitpid(pid, nullptr, WNOHANG) == 0) {
      ::kill(pid, SIGKILL);
      ::waitpid(pid, nullptr, 0);
    }
  }
};

Child spawn(const std::string& config, const std::string& tag) {
  Child c;
  c.err_path = ::testing::TempDir() + "ff_prog_" + tag + ".err";
  const std::string exe = programPath();
  c.pid = ::fork();
  if (c.pid == 0) {
    const int fd = ::open(c.err_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    ::dup2(fd, 2);
    ::dup2(fd, 1);
    ::execl(exe.c_str(), exe.c_str(), "--config", config.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  return c;
}

int waitExit(Child& c, std::chrono::milliseconds timeout) {
  const pid_t pid = c.pid;
  c.pid = -1;  // reaped here
  const auto end = std::chrono::steady_clock::now() + timeout;
  int st = 0;
  while (std::chrono::steady_clock::now() < end) {
    const pid_t r = ::waitpid(pid, &st, WNOHANG);
    if (r == pid) return WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
    std::this_thread::sleep_for(10ms);
  }
  ::kill(pid, SIGKILL);
  ::waitpid(pid, &st, 0);
  return -1;
}

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string writeConfig(const std::string& tag, const std::string& device, const std::string& extra = "") {
  const std::string path = ::testing::TempDir() + "ff_prog_" + tag + ".toml";
  std::ofstream f(path);
  f << "[camera]\nbackend = \"sim\"\nwidth_px = 160\nheight_px = 120\ncx_px = 79.5\ncy_px = 59.5\nf_px = 138.6\n"
    << "[motor]\ntransport = \"serial\"\nserial_path = \"" << device << "\"\n"
    << "[light]\nbackend = \"sim\"\n"
    << "[rt]\nrequired = false\n"
    // CI may deny SCHED_FIFO: wider tick tolerance so SCHED_OTHER wake-ups on a loaded box do not
    // latch tick_jitter before the signal under test (the default 5 ms is for the robot).
    << "[supervisor]\ntick_tolerance_us = 15000\n"
    << "[log]\ncsv_path = \"" << ::testing::TempDir() << "ff_prog_" << tag << ".csv\"\n"
    << "[sim]\nstep = \"constant\"\nconstant_v_mps = 0.2\n"
    << extra;
  return path;
}

class Program : public ::testing::Test {
 protected:
  void SetUp() override {
    if (::access(programPath().c_str(), X_OK) != 0) GTEST_SKIP() << "footfollow not built at " << programPath();
    ASSERT_TRUE(fake_.openPty().has_value());
    ASSERT_TRUE(fake_.startThread(clock_).has_value());
  }
  void TearDown() override { fake_.stopThread(); }
  bool waitMoving(std::chrono::milliseconds timeout) {
    const auto end = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < end) {
      if (fake_.truth().v_mps > 0.15) return true;
      std::this_thread::sleep_for(10ms);
    }
    return false;
  }
  ff::hal::LinuxClock clock_;
  ff::hal::sim::FakePioneer fake_;
};

TEST_F(Program, SigtermShutsDownCleanly) {
  Child c = spawn(writeConfig("term", fake_.devicePath()), "term");
  ASSERT_TRUE(waitMoving(8s)) << slurp(c.err_path);
  const std::size_t before = fake_.commandCount();
  ::kill(c.pid, SIGTERM);
  const int rc = waitExit(c, 5s);
  EXPECT_EQ(rc, 0) << slurp(c.err_path);
  const auto cmds = fake_.commands();
  bool vel0 = false, enable0 = false, close = false;
  for (std::size_t i = before; i < cmds.size(); ++i) {
    vel0 |= cmds[i].cmd == 11 && cmds[i].arg == 0;
    enable0 |= cmds[i].cmd == 4 && cmds[i].arg == 0;
    close |= cmds[i].cmd == 2;
  }
  EXPECT_TRUE(vel0) << "no VEL 0 after SIGTERM";
  EXPECT_TRUE(enable0) << "no ENABLE 0 after SIGTERM";
  EXPECT_TRUE(close) << "no CLOSE after SIGTERM";
  std::this_thread::sleep_for(1200ms);  // decelerate at 300 mm/s^2
  const auto t = fake_.truth();
  EXPECT_FALSE(t.motors_enabled);
  EXPECT_FALSE(t.open);
  EXPECT_NEAR(t.v_mps, 0.0, 1e-6);
  const std::string err = slurp(c.err_path);
  EXPECT_NE(err.find("shut down after"), std::string::npos) << err;
}

TEST_F(Program, SigkillLeavesTheRobotToItsOwnWatchdog) {
  Child c = spawn(writeConfig("kill", fake_.devicePath()), "kill");
  ASSERT_TRUE(waitMoving(8s)) << slurp(c.err_path);
  const auto t_kill = std::chrono::steady_clock::now();
  const std::int64_t t_kill_ns = clock_.now_ns();
  ::kill(c.pid, SIGKILL);
  EXPECT_EQ(waitExit(c, 2s), 128 + SIGKILL);
  bool stopped = false;
  while (std::chrono::steady_clock::now() - t_kill < 5s) {
    const auto t = fake_.truth();
    if (t.watchdog_tripped && t.v_mps == 0.0) {
      stopped = true;
      break;
    }
    std::this_thread::sleep_for(10ms);
  }
  const auto t = fake_.truth();
  ASSERT_TRUE(stopped) << "the fake robot did not stop on its own watchdog; v=" << t.v_mps;
  const double trip_s = static_cast<double>(t.watchdog_trip_ns - t_kill_ns) / 1e9;
  const double rest_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_kill).count();
  std::printf("[program] SIGKILL while driving at %.2f m/s: robot watchdog tripped %.2f s after the kill, wheels at rest "
              "after %.2f s\n",
              t.v_set_mps, trip_s, rest_s);
  EXPECT_GT(trip_s, 1.5);  // the robot's own 2 s watchdog, counted from the last packet
  EXPECT_LT(trip_s, 2.5);
}

TEST_F(Program, BadConfigExitsNonZeroWithoutTraffic) {
  const std::string cfg = writeConfig("bad", fake_.devicePath(), "[limits]\nv_max_mps = 9.0\n");
  Child c = spawn(cfg, "bad");
  EXPECT_EQ(waitExit(c, 5s), 2);
  const std::string err = slurp(c.err_path);
  EXPECT_NE(err.find("'limits.v_max_mps' must be number in [0.05, 1.5] m/s (got 9)"), std::string::npos) << err;
  std::this_thread::sleep_for(200ms);
  EXPECT_EQ(fake_.commandCount(), 0u) << "a bad config must not talk to the robot at all";
}

}  // namespace
