#include "experiment_stats.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace ff::tool {

const char* prettyMethod(track::Method m) { return m == track::Method::kRgb ? "RGB" : "H′"; }

Stats stats(const std::vector<Trial>& ts, track::Method m) {
  Stats s;
  double sum = 0, sq = 0, dr = 0, dr2 = 0, dm = 0, lp = 0, lat = 0, ft = 0, fs = 0, fq = 0;
  int nd = 0;
  for (const Trial& t : ts) {
    if (t.method != m) continue;
    if (!t.out.ok) { ++s.errors; continue; }
    const platform::sim::RunSummary& r = t.out.summary;
    ++s.n;
    s.failed += r.failure.failed ? 1 : 0;
    s.censored += r.censored ? 1 : 0;
    if (r.failure.failed) {
      ft += r.failure.failT_s;
      fs += r.minLux;
      fq += r.minLux * r.minLux;
      s.failedLit += r.failure.failLux >= 20.0 ? 1 : 0;
    }
    s.minLux.push_back(r.minLux);
    sum += r.minLux;
    sq += r.minLux * r.minLux;
    if (r.followFrames > 0) {
      dr += r.distErrRms_m;
      dr2 += r.distErrRms_m * r.distErrRms_m;
      dm += r.distErrMean_m;
      lp += r.lpErrMean_px;
      lat += r.latencyMean_ms;
      ++nd;
    }
  }
  if (s.n > 0) {
    s.mean = sum / s.n;
    s.sd = s.n > 1 ? std::sqrt(std::max(0.0, (sq - s.n * s.mean * s.mean) / (s.n - 1))) : 0.0;
  }
  if (nd > 0) {
    s.distRmsMean = dr / nd;
    s.distRmsSd = nd > 1 ? std::sqrt(std::max(0.0, (dr2 - nd * s.distRmsMean * s.distRmsMean) / (nd - 1))) : 0.0;
    s.distMeanMean = dm / nd;
    s.lpMean = lp / nd;
    s.latencyMean_ms = lat / nd;
  }
  if (s.failed > 0) {
    s.failTMean = ft / s.failed;
    s.failedMean = fs / s.failed;
    s.failedSd = s.failed > 1 ? std::sqrt(std::max(0.0, (fq - s.failed * s.failedMean * s.failedMean) / (s.failed - 1))) : 0.0;
  }
  return s;
}

std::string table1(const std::vector<track::Method>& methods, const std::vector<Stats>& st, const std::vector<std::string>& settings) {
  char line[1024];
  std::string table =
      "| method | trials | failed | censored (never failed) | min. illuminance, mean ± sd (lx) | paper (lx) | failed trials only: "
      "min. illuminance (lx) | failed in the lit part (≥ 20 lx) | distance error RMS, mean ± sd "
      "over trials (m) | mean distance error (m) | mean lowest-point error (px) | capture → command (ms) |\n"
      "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |\n";
  for (std::size_t mi = 0; mi < methods.size(); ++mi) {
    const Stats& s = st[mi];
    char failedOnly[64] = "–";
    if (s.failed > 0) std::snprintf(failedOnly, sizeof failedOnly, "%.2f ± %.2f", s.failedMean, s.failedSd);
    std::snprintf(line, sizeof line, "| %s | %d%s | %d | %d | **%.2f ± %.2f** | %s | %s | %d | %.3f ± %.3f | %+.3f | %.1f | %.1f |\n",
                  prettyMethod(methods[mi]), s.n, s.errors ? (" (+" + std::to_string(s.errors) + " errors)").c_str() : "", s.failed,
                  s.censored, s.mean, s.sd, methods[mi] == track::Method::kRgb ? "7.2 ± 0.4" : "2.0 ± 0.1", failedOnly, s.failedLit,
                  s.distRmsMean, s.distRmsSd, s.distMeanMean, s.lpMean, s.latencyMean_ms);
    table += line;
  }
  if (!settings.empty()) {
    table += "\nConfiguration changed for this run (all methods alike):";
    for (const std::string& kv : settings) table += " `" + kv + "`";
    table += "\n";
  }
  return table;
}

}  // namespace ff::tool
