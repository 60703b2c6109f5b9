#pragma once
// Table 1's statistics over the trials of one method: how many failed, the minimum illuminance
// (mean and sd, censored trials included at the lowest light they reached), the breaking points of
// the failed trials alone, failures in the lit part, distance keeping and lowest-point errors.
// Thread: any. Allocates.
#include <cstdint>
#include <string>
#include <vector>

#include "footfollow/track/feature.hpp"
#include "sim_report.hpp"

namespace ff::tool {

struct Trial {
  track::Method method = track::Method::kHprime;
  std::uint64_t seed = 0;
  int index = 0;
  SimRunOutcome out;
  double wall_s = 0.0;
};

struct Stats {
  int n = 0, failed = 0, censored = 0, errors = 0;
  double mean = 0, sd = 0, distRmsMean = 0, distRmsSd = 0, distMeanMean = 0, lpMean = 0, failTMean = 0;
  double failedMean = 0, failedSd = 0;  // over the trials that failed only (their breaking points)
  int failedLit = 0;                    // failed while the feet were still at >= 20 lx (not a light limit)
  double latencyMean_ms = 0;            // frame capture -> command tick, mean over trials
  std::vector<double> minLux;
};

[[nodiscard]] Stats stats(const std::vector<Trial>& ts, track::Method m);
// The Markdown Table 1 for these methods (one row each).
[[nodiscard]] std::string table1(const std::vector<track::Method>& methods, const std::vector<Stats>& st,
                                 const std::vector<std::string>& settings);
[[nodiscard]] const char* prettyMethod(track::Method m);

}  // namespace ff::tool
