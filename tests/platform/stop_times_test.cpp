// Fault injection in real time (LinuxClock, the control loop on a SCHED_FIFO thread when
// permitted, the frame and light threads running): for each stop condition, the time from the
// moment the condition became true to the first zero wheel command, and the motors disabled
// right after it in the same tick. Prints a table of the measured stop times.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <string>
#include <thread>
#include <vector>

#include "fakes.hpp"
#include "footfollow/hal/linux/linux_clock.hpp"
#include "footfollow/platform/control_loop.hpp"
#include "footfollow/platform/frame_worker.hpp"
#include "footfollow/platform/light_worker.hpp"
#include "footfollow/platform/rt_thread.hpp"
#include "footfollow/platform/signals.hpp"

namespace ff::platform {
namespace {

constexpr std::int64_t kMs = 1'000'000;
constexpr std::int64_t kPeriod_ns = 20 * kMs;   // 50 Hz
constexpr std::int64_t kMargin_ns = 10 * kMs;   // "one tick plus margin"

// LinuxClock that can be told to oversleep the next deadline (tick-jitter injection).
class JitterClock final : public hal::Clock {
 public:
  std::int64_t now_ns() const override { return real_.now_ns(); }
  void sleepUntil(std::int64_t t_ns) override {
    if (oversleep_ns.load() > 0 && std::this_thread::get_id() == loop_thread) {
      t_late_deadline_ns = t_ns;
      t_ns += oversleep_ns.exchange(0);
    }
    real_.sleepUntil(t_ns);
  }
  std::atomic<std::int64_t> oversleep_ns{0};
  std::atomic<std::int64_t> t_late_deadline_ns{0};
  std::thread::id loop_thread{};

 private:
  hal::LinuxClock real_;
};

struct StopTime {
  std::string condition;
  double zero_ms;     // condition true -> zero command
  double disable_ms;  // condition true -> ENABLE 0
};
std::vector<StopTime>& table() {
  static std::vector<StopTime> t;
  return t;
}

class StopTimes : public ::testing::Test {
 protected:
  StopTimes() : link_(clock_), camera_(clock_, 33 * kMs), step_(clock_), light_(clock_) {}

  void start(const std::atomic<bool>* shutdown = nullptr) {
    LightWorker* lw = new LightWorker(clock_, light_, light_status_, 20 * kMs);
    light_worker_.reset(lw);
    light_worker_->once();
    light_worker_->start();
    FrameWorkerWiring fw;
    fw.clock = &clock_;
    fw.camera = &camera_;
    fw.step = &step_;
    fw.out = &firmware_;
    fw.motor_state = &motor_state_;
    fw.light = &light_status_;
    fw.acquire_timeout_ms = 100;
    frames_ = std::make_unique<FrameWorker>(fw);
    (void)camera_.start();
    RtSettings vision;  // as the program: SCHED_FIFO below the tick (falls back when refused)
    vision.priority = 70;
    vision.lock_memory = false;
    vision.prefault_stack_bytes = 64 * 1024;
    ASSERT_TRUE(frames_->start(vision));
    ControlLoopWiring w;
    w.clock = &clock_;
    w.link = &link_;
    w.firmware = &firmware_;
    w.motor_state = &motor_state_;
    w.light = &light_status_;
    w.shutdown = shutdown != nullptr ? shutdown : &quit_;
    cfg_.tick_period_ns = kPeriod_ns;
    // Wider than the 5 ms default so a CI box without SCHED_FIFO does not stop on jitter before
    // the fault under test is injected (the LateTick case oversleeps past this).
    cfg_.tick_tolerance_ns = 18 * kMs;  // < the 20 ms period; holds beside a CPU hog (measured)
    loop_ = std::make_unique<ControlLoop>(w, cfg_);
    // Let the first frame through before the loop starts.
    std::this_thread::sleep_for(std::chrono::milliseconds(60));
    RtSettings rt;
    rt.priority = 80;
    // As the program (FollowStack::startThreads): begin() on the RT thread after its set-up
    // (mlockall of a large test process can take tens of ms on a loaded machine), so the first
    // deadline is not already late.
    ASSERT_TRUE(rt_.start(rt, [this] {
      clock_.loop_thread = std::this_thread::get_id();
      began_.store(loop_->begin().has_value());
      loop_->run();
    }));
    const RtReport rep = rt_.report();
    if (!rep.complete()) std::fprintf(stderr, "[stop_times] RT warning: %s\n", rep.warning);
    std::this_thread::sleep_for(std::chrono::milliseconds(400));
    ASSERT_TRUE(began_.load()) << "ENABLE 1 failed (or not yet run)";
    ASSERT_EQ(loop_->stopReason(), Fault::kNone) << faultName(loop_->stopReason());
    ASSERT_GT(link_.nonZeroSendsAfter(0), 10) << "the robot should be moving before the fault";
  }

  // Waits for the stop, ends the run, and checks + records the latency from t_condition_ns.
  void finish(const char* name, Fault expect, std::int64_t t_condition_ns) {
    for (int i = 0; i < 200 && loop_->stopReason() == Fault::kNone; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(5));
    std::this_thread::sleep_for(std::chrono::milliseconds(60));
    quit_ = true;
    rt_.join();
    frames_->stop();
    light_worker_->stop();
    EXPECT_EQ(loop_->stopReason() == Fault::kShutdown && expect != Fault::kShutdown ? Fault::kNone : loop_->stopReason(),
              expect);
    ASSERT_GT(t_condition_ns, 0) << name << ": the condition time was not recorded";
    const int iz = link_.firstZeroSendIndexAfter(t_condition_ns - 2 * kMs);
    ASSERT_GE(iz, 0) << name << ": no zero command";
    const int id = link_.firstIndex(test::RecordingLink::Ev::kDisable, link_.event(iz).t_ns);
    ASSERT_GE(id, 0) << name << ": motors never disabled";
    EXPECT_EQ(id, iz + 1) << name << ": ENABLE 0 must follow the zero command in the same tick";
    const double zero_ms = static_cast<double>(link_.event(iz).t_ns - t_condition_ns) / 1e6;
    const double dis_ms = static_cast<double>(link_.event(id).t_ns - t_condition_ns) / 1e6;
    table().push_back({name, zero_ms, dis_ms});
    EXPECT_LE(link_.event(iz).t_ns - t_condition_ns, kPeriod_ns + kMargin_ns) << name;
    // Not premature: before the condition held the robot was still being driven.
    EXPECT_GT(link_.nonZeroSendsAfter(t_condition_ns - 60 * kMs), 0) << name << ": stopped before the condition";
    // And never moves again.
    EXPECT_EQ(link_.nonZeroSendsAfter(link_.event(iz).t_ns), 0) << name;
  }

  static void TearDownTestSuite() {
    std::printf("\nMeasured stop times (50 Hz tick, condition true -> command):\n");
    std::printf("| condition | zero command (ms) | motors disabled (ms) |\n| --- | --- | --- |\n");
    for (const auto& s : table()) std::printf("| %s | %.2f | %.2f |\n", s.condition.c_str(), s.zero_ms, s.disable_ms);
    std::fflush(stdout);
  }

  JitterClock clock_;
  test::RecordingLink link_;
  test::ScriptedCamera camera_;
  test::ScriptedStep step_;
  test::ScriptedLight light_;
  LightStatus light_status_;
  TripleBuffer<FirmwareOutput> firmware_;
  TripleBuffer<hal::MotorState> motor_state_;
  SupervisorConfig cfg_;
  std::atomic<bool> quit_{false};
  std::atomic<bool> began_{false};  // ControlLoop::begin() succeeded on the RT thread
  std::unique_ptr<LightWorker> light_worker_;
  std::unique_ptr<FrameWorker> frames_;
  std::unique_ptr<ControlLoop> loop_;
  RtThread rt_;
};

TEST_F(StopTimes, NoFrame) {
  start();
  camera_.frozen = true;
  std::this_thread::sleep_for(std::chrono::milliseconds(150));  // the in-flight frame finishes
  finish("no frame for > T_frame (200 ms)", Fault::kFrameTimeout, step_.t_last_end_ns.load() + cfg_.frame_timeout_ns);
}

TEST_F(StopTimes, StepOverrun) {
  start();
  step_.extra_ns = 50 * kMs;  // budget 40 ms
  std::this_thread::sleep_for(std::chrono::milliseconds(150));
  finish("firmware step over budget", Fault::kOverrun, step_.t_first_slow_end_ns.load());
}

TEST_F(StopTimes, TargetLost) {
  start();
  step_.lost = true;
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  finish("target lost", Fault::kTrackLost, step_.t_first_lost_end_ns.load());
}

TEST_F(StopTimes, LinkError) {
  start();
  link_.poll_error = true;
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  finish("motor link error", Fault::kLinkLost, link_.t_first_poll_error_ns.load());
}

TEST_F(StopTimes, StatusSilent) {
  start();
  link_.sip_alive = false;
  std::this_thread::sleep_for(std::chrono::milliseconds(400));
  finish("status packets stop > 300 ms", Fault::kLinkLost, link_.t_last_packet_ns.load() + cfg_.status_timeout_ns);
}

TEST_F(StopTimes, LightSensorFails) {
  start();
  light_.broken = true;
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  finish("light sensor read fails", Fault::kLightSensor, light_.t_first_fail_ns.load());
}

TEST_F(StopTimes, EStop) {
  start();
  const std::int64_t t = clock_.now_ns();
  link_.estop = true;
  finish("robot e-stop flag", Fault::kEStop, t);
}

TEST_F(StopTimes, LateTick) {
  start();
  clock_.oversleep_ns = 24 * kMs;  // tolerance 18 ms
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  finish("tick late by 24 ms (tolerance 18 ms)", Fault::kTickJitter, clock_.t_late_deadline_ns.load() + cfg_.tick_tolerance_ns);
}

TEST_F(StopTimes, Sigint) {
  resetSignalFlagsForTest();
  ASSERT_TRUE(installSignalHandlers().has_value());
  start(&stopFlag());
  const std::int64_t t = clock_.now_ns();
  std::raise(SIGINT);
  EXPECT_TRUE(stopRequested());
  EXPECT_EQ(stopSignal(), SIGINT);
  rt_.join();  // run() returns by itself after the shutdown tick
  finish("SIGINT", Fault::kShutdown, t);
  resetSignalFlagsForTest();
  std::signal(SIGINT, SIG_DFL);
  std::signal(SIGTERM, SIG_DFL);
}

TEST_F(StopTimes, NoAutomaticRestartWhenTheLinkComesBack) {
  start();
  link_.poll_error = true;
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  ASSERT_EQ(loop_->stopReason(), Fault::kLinkLost);
  link_.poll_error = false;  // the link is back
  const std::int64_t t_back = clock_.now_ns();
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  EXPECT_EQ(loop_->stopReason(), Fault::kLinkLost);
  EXPECT_EQ(link_.nonZeroSendsAfter(t_back), 0) << "the robot moved again on its own";
  EXPECT_GE(link_.sendsAfter(t_back), 20) << "zero keep-alives must continue every tick";
  EXPECT_LT(link_.firstIndex(test::RecordingLink::Ev::kEnable, t_back), 0) << "motors re-enabled on their own";
  // An explicit re-arm (all clear, firmware command zero) restarts.
  step_.v_mps = 0.0f;
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  step_.lost = false;
  loop_->requestRearm();
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  EXPECT_EQ(loop_->stopReason(), Fault::kNone);
  EXPECT_GE(link_.firstIndex(test::RecordingLink::Ev::kEnable, t_back), 0);
  step_.v_mps = 0.2f;
  const std::int64_t t_go = clock_.now_ns();
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  EXPECT_GT(link_.nonZeroSendsAfter(t_go), 3);
  quit_ = true;
  rt_.join();
  frames_->stop();
  light_worker_->stop();
}

TEST_F(StopTimes, RearmIsRefusedWhileCommandNotZero) {
  start();
  link_.poll_error = true;
  std::this_thread::sleep_for(std::chrono::milliseconds(60));
  link_.poll_error = false;
  std::this_thread::sleep_for(std::chrono::milliseconds(60));
  loop_->requestRearm();  // firmware still commands 0.3 m/s
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  EXPECT_EQ(loop_->stopReason(), Fault::kLinkLost);
  quit_ = true;
  rt_.join();
  frames_->stop();
  light_worker_->stop();
}

}  // namespace
}  // namespace ff::platform
