#pragma once
// The program's run, after the configuration was loaded: open the devices (motors stay
// disabled on any failure), start the stack's threads, supervise from the main thread (re-arm
// requests, stop reasons, hardware-watchdog kicks, the perf report, the sim duration), then shut
// down: zero, ENABLE 0, CLOSE. Exit codes: 0 clean shutdown, 1 device error, 2 bad config,
// 3 real time required but refused. Thread: the main thread.
#include "footfollow/platform/config.hpp"

namespace ff::program {

[[nodiscard]] int run(const platform::Config& cfg);

}  // namespace ff::program
