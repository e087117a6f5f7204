#include "sigel/report/fitness_summary.h"

#include <algorithm>
#include <cmath>
#include <map>

#include "sigel/store/store.h"

namespace sigel::report {

MeanSe MeanAndSe(std::span<const double> values) {
  if (values.empty()) return {};
  const auto n = static_cast<double>(values.size());
  double mean = 0.0;
  for (double v : values) mean += v;
  mean /= n;
  if (values.size() < 2) return {mean, 0.0};
  double ss = 0.0;
  for (double v : values) ss += (v - mean) * (v - mean);
  return {mean, std::sqrt(ss / (n - 1.0)) / std::sqrt(n)};
}

std::vector<double> FitnessSummary::BestPerRun() const {
  std::vector<double> out;
  out.reserve(runs.size());
  for (const RunBest& r : runs) out.push_back(r.best);
  return out;
}

FitnessSummary Summarise(const std::vector<std::vector<evo::GenerationStats>>& per_run) {
  FitnessSummary s;
  std::map<int, std::pair<std::vector<double>, std::vector<double>>> by_generation;
  std::vector<double> reached;
  for (std::size_t r = 0; r < per_run.size(); ++r) {
    const auto& run = per_run[r];
    if (run.empty()) continue;
    RunBest best{static_cast<int>(r), run.front().best, run.front().generation, run.back().generation};
    double wall = 0.0;
    for (const evo::GenerationStats& g : run) {
      if (g.best > best.best) {
        best.best = g.best;
        best.reached = g.generation;
      }
      s.evaluations += g.evaluations;
      s.cache_hits += g.cache_hits;
      s.simulated_steps += g.simulated_steps;
      wall += g.wall_seconds;
      by_generation[g.generation].first.push_back(g.best);
      by_generation[g.generation].second.push_back(g.mean);
    }
    s.runs.push_back(best);
    reached.push_back(best.reached);
    s.wall_seconds = std::max(s.wall_seconds, wall);
  }
  for (const auto& [generation, values] : by_generation) {
    s.bands.push_back({generation, values.first.size(), MeanAndSe(values.first), MeanAndSe(values.second)});
  }
  s.best = MeanAndSe(s.BestPerRun());
  s.reached_mean = MeanAndSe(reached).mean;
  return s;
}

std::vector<std::vector<evo::GenerationStats>> StatsPerRun(const store::Store& store) {
  std::vector<std::vector<evo::GenerationStats>> out;
  for (const store::RunRecord& r : store.Runs()) out.push_back(store.Stats(r.run));
  return out;
}

void CutAtEvaluations(std::vector<evo::GenerationStats>& run, std::int64_t budget) {
  std::int64_t total = 0;
  for (std::size_t g = 0; g < run.size(); ++g) {
    total += run[g].evaluations;
    if (total >= budget) {
      run.resize(g + 1);
      return;
    }
  }
}

}  // namespace sigel::report
