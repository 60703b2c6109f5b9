#include "footfollow/platform/sim/sim_base.hpp"

namespace ff::platform::sim {

SimBase::~SimBase() = default;

Result<std::unique_ptr<SimBase>> makeSimBase(const SimDevicePlan& plan, const Config& c, hal::SimClock& clock,
                                             std::string* why) {
  return plan.can_bus ? makeCanSimBase(plan, clock, why) : makeArcosSimBase(plan, c, clock, why);
}

}  // namespace ff::platform::sim
