#pragma once
// Everything derived from the configuration, in one place. Each function reads only a checked
// Config (parseConfig/loadConfig/checkConfig) and returns the struct a component takes:
//   firmwareConfig     the firmware's own parameters, as declared (no value is computed);
//   supervisorConfig   [supervisor] + tick_period_ns = 1 s / rt.tick_hz;
//   arcosLinkConfig    [motor] + the link's clamp = limits.v_max/w_max, the base's ramps
//                      (SETA accel/decel) = limits.a_max / limits.brake_decel, and the SIP
//                      timeout = supervisor.status_timeout + 200 ms (the supervisor acts first);
//   cia402LinkConfig   [can] (node ids, heartbeat, SYNC, wheel geometry);
//   linkFreshness_ns   supervisor.status_timeout: the firmware adapter counts the base as
//                      connected only while a status packet arrived within it.
// Thread: init only. Deterministic: yes.
#include <cstdint>

#include "footfollow/follow/firmware_step.hpp"
#include "footfollow/hal/linux/arcos_link.hpp"
#include "footfollow/hal/linux/cia402_link.hpp"
#include "footfollow/platform/config.hpp"
#include "footfollow/platform/supervisor.hpp"

namespace ff::platform {

inline constexpr int kSipTimeoutMargin_ms = 200;  // ARCOS link timeout beyond the supervisor's

[[nodiscard]] follow::FirmwareConfig firmwareConfig(const Config& c);
[[nodiscard]] SupervisorConfig supervisorConfig(const Config& c);
[[nodiscard]] hal::ArcosLinkConfig arcosLinkConfig(const Config& c);
[[nodiscard]] hal::Cia402LinkConfig cia402LinkConfig(const Config& c);
[[nodiscard]] std::int64_t linkFreshness_ns(const Config& c);

}  // namespace ff::platform
