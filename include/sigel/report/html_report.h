// `sigel report`: one self-contained HTML page (and SVG and CSV files beside it) comparing one or
// several experiments: parameters side by side, fitness curves with the standard error across
// runs (and the experiments' best fitness in one chart), the best fitness per run and when it was
// reached, the cost of each experiment, a two-sided Mann-Whitney U test of the runs' best fitness
// for every pair of experiments, and the best program, introns marked. With an evaluation budget
// every run is cut at the same number of evaluations, so that experiments whose generations cost
// differently (a crossover tournament makes two children, a mutation one) are compared on one
// budget.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace sigel::report {

struct ReportDef {
  std::vector<std::string> dirs;  // output folders of `sigel run`, each once
  std::string out = "report.html";
  std::int64_t evaluations = 0;    // cut every run where its evaluations reach this; 0: not at all
  bool equal_evaluations = false;  // cut at the evaluations of the run that made the fewest
};

// checks every output path, then writes the page, its charts and its statistics; returns the
// lines that summarise it (per experiment, per pair, and the files written). InputError for a
// folder given twice, one without a stored generation, or a budget a run does not reach.
std::string WriteReport(const ReportDef& def);

}  // namespace sigel::report
