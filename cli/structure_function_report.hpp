// The accuracy figure of every fBm run (`proc terrain`, `proc fractal
// plasma`): the requested Hurst exponent against the one the structure
// function of a seeded subsample of point pairs measures (issue 14).
#pragma once

#include <string>

#include "common.hpp"
#include "proc/core/format.hpp"
#include "proc/terrain/analysis.hpp"

namespace proc::cli {

/// Adds results.structure_function and the structure_function.* metrics, timed
/// as the stage "structure function". Skipped (nothing added) when neither
/// the summary nor --json will show it.
inline void reportStructureFunction(Report& report, const CommonOptions& common, const Grid<float>& height,
                                    double requestedHurst) {
  if (common.quiet && !common.json) return;
  Stats& stats = report.stats();
  StageTimer timer(&stats, "structure function");
  const auto fit = terrain::structureFunctionFit(height);
  timer.stop();
  auto& j = report.results()["structure_function"];
  j["requested_hurst"] = requestedHurst;
  stats.setMetric("structure_function.requested_hurst", requestedHurst);
  if (!fit) {
    j["measured_hurst"] = nullptr;
    j["reason"] =
        "fewer than three lags 2, 4, 8, ... <= min(width, height) / 8 (needs 64x64), or a flat field";
    return;
  }
  const std::int64_t pairs = fit->pairsPerLag * std::int64_t(fit->lags.size());
  j["measured_hurst"] = fit->hurst;
  j["confidence_95"] = fit->confidence;
  j["interval_95"] = {fit->hurst - fit->confidence, fit->hurst + fit->confidence};
  j["standard_error"] = fit->standardError;
  j["interval"] =
      "t(0.975, lags - 2) x the standard error of the least-squares slope of log S(r) on log r, halved";
  j["law"] = "S(r) = E[(h(x + r) - h(x))^2] ~ r^(2H), H = slope / 2";
  j["lag_min"] = fit->lags.front();
  j["lag_max"] = fit->lags.back();
  j["lags"] = fit->lags;
  j["structure"] = fit->structure;
  j["pairs_per_lag"] = fit->pairsPerLag;
  j["pairs"] = pairs;
  j["axes"] = "x and y, half the pairs each";
  stats.setMetric("structure_function.hurst", fit->hurst,
                  cat("± ", fit->confidence, " (95 %, requested ", requestedHurst, "; lags ",
                      fit->lags.front(), " … ", fit->lags.back(), ", ", pairs, " pairs)"));
}

}  // namespace proc::cli
