#include "footfollow/platform/config_derive.hpp"

namespace ff::platform {

follow::FirmwareConfig firmwareConfig(const Config& c) { return c.firmware; }

SupervisorConfig supervisorConfig(const Config& c) {
  SupervisorConfig s = c.supervisor;
  s.tick_period_ns = static_cast<std::int64_t>(1e9 / c.rt.tick_hz + 0.5);
  return s;
}

hal::ArcosLinkConfig arcosLinkConfig(const Config& c) {
  hal::ArcosLinkConfig a = c.motor.arcos;
  const auto& lim = c.firmware.loop.limits;
  a.max_v_mps = static_cast<float>(lim.v_max_mps);
  a.max_w_radps = static_cast<float>(lim.w_max_radps);
  // The base ramps like the firmware: accel = a_max, decel = the braking-distance cap's.
  a.set_accel_mmps2 = static_cast<int>(lim.a_max_mps2 * 1000.0 + 0.5);
  a.set_decel_mmps2 = static_cast<int>(lim.brake_decel_mps2 * 1000.0 + 0.5);
  a.sip_timeout_ms = static_cast<int>(c.supervisor.status_timeout_ns / 1'000'000) + kSipTimeoutMargin_ms;
  return a;
}

hal::Cia402LinkConfig cia402LinkConfig(const Config& c) { return c.can.link; }

std::int64_t linkFreshness_ns(const Config& c) { return c.supervisor.status_timeout_ns; }

}  // namespace ff::platform
