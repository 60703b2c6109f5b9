#pragma once
// One simulated run with its outputs, shared by `simulate` and `experiment`: runs a
// platform::sim::SimRun to its end and writes, as asked, the per-frame CSV (run.csv), the plots
// (lux, lux_vs_x, distance, error), overlay frames in the style of the paper's Figs. 8-9, and
// summary.{txt,json}. Thread: any (one run per thread; runs share nothing).
#include <string>
#include <vector>

#include "footfollow/platform/sim/sim_run.hpp"

namespace ff::tool {

struct SimRunOptions {
  platform::sim::SimRunConfig cfg;
  std::vector<std::string> configFiles;  // the layers cfg.program came from (for the summary)
  std::string outDir;                    // empty: nothing written
  bool progress = true;                  // a line per simulated second
  bool csv = true, plots = true, overlays = true;
  std::vector<double> overlayTimes;      // empty: 6 moments spread over the run
  std::string tag;                       // prefix of progress lines
};

struct SimRunOutcome {
  bool ok = false;
  std::string error;
  platform::sim::RunSummary summary;
  double targetDistance_m = 0.0;
  std::uint64_t hash = 0;                // SimRun::hash(): equal for equal configuration and seed
  std::vector<std::string> overlayFiles;
};

[[nodiscard]] SimRunOutcome runSimulation(const SimRunOptions& o);
[[nodiscard]] std::string summaryJson(const SimRunOptions& o, const SimRunOutcome& r);

}  // namespace ff::tool
