// The fake Pioneer under the program's ArcosLink (sim_base.hpp).
#include <memory>

#include "footfollow/hal/linux/arcos_link.hpp"
#include "footfollow/hal/linux/serial_port.hpp"
#include "footfollow/platform/sim/lockstep_transport.hpp"
#include "footfollow/platform/sim/sim_base.hpp"

namespace ff::platform::sim {
namespace {

class ArcosSimBase final : public SimBase {
 public:
  ArcosSimBase(const SimDevicePlan& plan, hal::SimClock& clock) : clock_(clock), fake_(plan.fake) {}
  [[nodiscard]] Status start(const SimDevicePlan& plan, const Config& c, std::string* why) {
    if (auto s = fake_.openPty(); !s) {
      if (why != nullptr) *why = "sim: cannot open the fake Pioneer's pty";
      return s;
    }
    serial_ = std::make_unique<hal::SerialPort>(fake_.devicePath(), c.motor.baud);
    lockstep_ = std::make_unique<LockstepTransport>(*serial_, fake_, clock_);
    link_ = std::make_unique<hal::ArcosLink>(*lockstep_, clock_, plan.link);
    return {};
  }
  [[nodiscard]] Status openLink(std::string* why) override {
    auto s = link_->open();
    if (!s && why != nullptr)
      *why = lockstep_->stalled() ? "sim: the lock-step channel stalled in the handshake"
                                  : "sim: the ARCOS handshake with the fake Pioneer failed";
    return s;
  }
  [[nodiscard]] hal::world::Pose2 service(std::int64_t t_ns) override {
    fake_.service(t_ns);
    const hal::sim::FakeGroundTruth t = fake_.truth();
    return hal::world::Pose2{t.x_m, t.y_m, t.theta_rad};
  }
  [[nodiscard]] hal::MotorLink& link() noexcept override { return *link_; }
  [[nodiscard]] bool stalled() const noexcept override { return lockstep_->stalled(); }
  [[nodiscard]] WireCounts wire() const noexcept override {
    return WireCounts{link_->stats().frames_sent, lockstep_->bytesToRobot(), lockstep_->bytesFromRobot()};
  }
  void closeLink() override { link_->close(); }
  [[nodiscard]] hal::sim::FakePioneer* pioneer() noexcept override { return &fake_; }

 private:
  hal::SimClock& clock_;
  hal::sim::FakePioneer fake_;
  std::unique_ptr<hal::SerialPort> serial_;
  std::unique_ptr<LockstepTransport> lockstep_;
  std::unique_ptr<hal::ArcosLink> link_;
};

}  // namespace

Result<std::unique_ptr<SimBase>> makeArcosSimBase(const SimDevicePlan& plan, const Config& c, hal::SimClock& clock,
                                                  std::string* why) {
  auto b = std::make_unique<ArcosSimBase>(plan, clock);
  if (auto s = b->start(plan, c, why); !s) return fail(s.error());
  return std::unique_ptr<SimBase>(std::move(b));
}

}  // namespace ff::platform::sim
