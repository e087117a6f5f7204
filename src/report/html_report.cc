#include "sigel/report/html_report.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "sigel/common/error.h"
#include "sigel/common/text_file.h"
#include "sigel/config/experiment.h"
#include "sigel/report/fitness_summary.h"
#include "sigel/stats/mann_whitney.h"
#include "sigel/store/store.h"
#include "sigel/vm/effective_code.h"
#include "sigel/vm/program_text.h"

namespace sigel::report {

namespace fs = std::filesystem;

namespace {

struct Loaded {
  std::string dir;
  store::ExperimentRecord record;
  config::Experiment experiment;
  std::vector<store::RunRecord> runs;
  std::vector<std::vector<evo::GenerationStats>> stats;  // per run, cut at the budget
  FitnessSummary summary;
  evo::Individual best_individual;
  int best_run = 0;
};

std::string Cost(const FitnessSummary& s) {
  return fmt::format(
      "{} evaluations ({:.1f} % from the evaluation cache), {:.3g} simulated steps, {:.0f} s wall "
      "time, {:.2f} evaluations/s",
      s.evaluations,
      s.evaluations > 0 ? 100.0 * static_cast<double>(s.cache_hits) / static_cast<double>(s.evaluations) : 0.0,
      static_cast<double>(s.simulated_steps), s.wall_seconds,
      s.wall_seconds > 0.0 ? static_cast<double>(s.evaluations) / s.wall_seconds : 0.0);
}

Loaded Load(const std::string& dir) {
  Loaded l;
  l.dir = dir;
  const store::Store s = store::Store::Open(dir, false);
  l.record = s.Experiment();
  l.experiment = config::ParseExperiment(l.record.resolved, s.path() + " (stored experiment)");
  l.runs = s.Runs();
  l.stats = StatsPerRun(s);
  return l;
}

std::int64_t TotalEvaluations(const std::vector<evo::GenerationStats>& run) {
  std::int64_t total = 0;
  for (const evo::GenerationStats& g : run) total += g.evaluations;
  return total;
}

// cuts the runs at `budget` evaluations (0: not at all), then finds the best program and the curves
void Finish(Loaded& l, std::int64_t budget) {
  const store::Store s = store::Store::Open(l.dir, false);
  bool have_best = false;
  for (std::size_t i = 0; i < l.runs.size(); ++i) {
    const store::RunRecord& r = l.runs[i];
    if (budget > 0) CutAtEvaluations(l.stats[i], budget);
    if (r.generation < 0) continue;
    const int generation = budget > 0 && !l.stats[i].empty() ? l.stats[i].back().generation : -1;
    for (const evo::Individual& ind : s.PopulationAt(r.run, generation)) {
      if (!have_best || ind.fitness > l.best_individual.fitness) {
        l.best_individual = ind;
        l.best_run = r.run;
        have_best = true;
      }
    }
  }
  if (!have_best) throw InputError(fmt::format("{}: no stored generation to report on", l.dir));
  l.summary = Summarise(l.stats);
}

// the budget every run is cut at: --evaluations N, or with --equal-evaluations the fewest any run has; 0 for none
std::int64_t Budget(const std::vector<Loaded>& all, std::int64_t evaluations, bool equal) {
  if (evaluations <= 0 && !equal) return 0;
  std::int64_t fewest = -1;
  std::string where;
  for (const Loaded& l : all) {
    for (std::size_t i = 0; i < l.runs.size(); ++i) {
      if (l.stats[i].empty()) continue;
      const std::int64_t total = TotalEvaluations(l.stats[i]);
      if (fewest < 0 || total < fewest) {
        fewest = total;
        where = fmt::format("{}: run {}", l.dir, l.runs[i].run);
      }
    }
  }
  if (fewest < 0) throw InputError(fmt::format("{}: no stored generation to report on", all.front().dir));
  if (equal) return fewest;
  if (evaluations > fewest) {
    throw InputError(fmt::format(
        "--evaluations {}: {} has made only {} evaluations, and every run must reach the budget (at most {}; "
        "--equal-evaluations takes that)",
        evaluations, where, fewest, fewest));
  }
  return evaluations;
}

std::string Escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '&':
        out += "&amp;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

struct Series {
  std::string label;
  const char* colour;
  const std::vector<GenerationBand>* bands;
  MeanSe GenerationBand::*value;  // the best or the mean fitness
};

// a step for about five labelled ticks over [0, span]: 1, 2 or 5 times a power of ten
double TickStep(double span) {
  const double raw = std::max(span, 1e-300) / 5.0;
  const double decade = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0}) {
    if (m * decade >= raw) return m * decade;
  }
  return 10.0 * decade;
}

// curves over generations, each the mean across runs with a ±1 SE band; labelled axes
std::string Chart(const std::string& title, const std::string& subtitle, const std::vector<Series>& series) {
  constexpr double kW = 640, kH = 340, kLeft = 64, kRight = 20, kTop = 50, kBottom = 44;
  int last = 1;
  double top = 0.0;
  for (const Series& s : series) {
    for (const GenerationBand& b : *s.bands) {
      last = std::max(last, b.generation);
      top = std::max(top, (b.*s.value).mean + (b.*s.value).se);
    }
  }
  if (top <= 0.0) top = 1.0;
  const double y_step = TickStep(top);
  top = std::ceil(top / y_step - 1e-9) * y_step;
  const auto span = static_cast<double>(last);
  auto x = [&](double g) { return kLeft + (kW - kLeft - kRight) * g / span; };
  auto y = [&](double v) { return kTop + (kH - kTop - kBottom) * (1.0 - v / top); };
  std::string svg = fmt::format(
      "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{0}\" height=\"{1}\" viewBox=\"0 0 {0} {1}\" "
      "font-family=\"sans-serif\" font-size=\"12\">\n<rect width=\"{0}\" height=\"{1}\" fill=\"white\"/>\n"
      "<text x=\"{2}\" y=\"18\" font-size=\"14\" font-weight=\"bold\">{3}</text>\n"
      "<text x=\"{2}\" y=\"35\" fill=\"#555\">{4}</text>\n",
      kW, kH, kLeft, Escape(title), Escape(subtitle));
  for (double v = 0.0; v <= top * (1.0 + 1e-9); v += y_step) {
    svg += fmt::format(
        "<line x1=\"{0}\" x2=\"{1}\" y1=\"{2:.1f}\" y2=\"{2:.1f}\" stroke=\"#ddd\"/>"
        "<text x=\"{3}\" y=\"{4:.1f}\" text-anchor=\"end\">{5:.3g}</text>\n",
        kLeft, kW - kRight, y(v), kLeft - 6, y(v) + 4, v);
  }
  const double x_step = std::max(1.0, TickStep(span));
  for (double g = 0.0; g <= span + 1e-9; g += x_step) {
    svg += fmt::format(
        "<line x1=\"{0:.1f}\" x2=\"{0:.1f}\" y1=\"{1}\" y2=\"{2}\" stroke=\"#999\"/>"
        "<text x=\"{0:.1f}\" y=\"{3}\" text-anchor=\"middle\">{4:.0f}</text>\n",
        x(g), kH - kBottom, kH - kBottom + 5, kH - kBottom + 18, g);
  }
  svg += fmt::format("<text x=\"{:.1f}\" y=\"{}\" text-anchor=\"middle\">generation</text>\n",
                     (kLeft + kW - kRight) / 2, kH - 6);
  svg += fmt::format("<text transform=\"translate(14,{:.1f}) rotate(-90)\" text-anchor=\"middle\">fitness</text>\n",
                     (kTop + kH - kBottom) / 2);
  for (std::size_t i = 0; i < series.size(); ++i) {
    const std::vector<GenerationBand>& bands = *series[i].bands;
    const MeanSe GenerationBand::*value = series[i].value;
    std::string line;
    std::string area;
    for (std::size_t k = 0; k < bands.size(); ++k) {
      const auto gx = x(bands[k].generation);
      const MeanSe v = bands[k].*value;
      line += fmt::format("{}{:.1f},{:.1f} ", k == 0 ? "M" : "L", gx, y(v.mean));
      area += fmt::format("{}{:.1f},{:.1f} ", k == 0 ? "M" : "L", gx, y(v.mean + v.se));
    }
    for (std::size_t k = bands.size(); k-- > 0;) {
      const MeanSe v = bands[k].*value;
      area += fmt::format("L{:.1f},{:.1f} ", x(bands[k].generation), y(v.mean - v.se));
    }
    svg += fmt::format("<path d=\"{}Z\" fill=\"{}\" fill-opacity=\"0.2\"/>\n", area, series[i].colour);
    svg += fmt::format("<path d=\"{}\" fill=\"none\" stroke=\"{}\" stroke-width=\"2\"/>\n", line, series[i].colour);
    svg += fmt::format("<text x=\"{}\" y=\"{:.0f}\" fill=\"{}\">{}</text>\n", kLeft + 10,
                       kTop + 14 + 16 * static_cast<double>(i), series[i].colour, Escape(series[i].label));
  }
  return svg + "</svg>\n";
}

std::string Runs(std::size_t n) { return fmt::format("{} run{}", n, n == 1 ? "" : "s"); }

constexpr const char* kColours[] = {"#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b", "#e377c2"};

// one experiment: the best and the mean fitness of its populations
std::string ExperimentChart(const Loaded& l) {
  return Chart(l.experiment.name,
               fmt::format("fitness over generations, {}: mean ± standard error", Runs(l.runs.size())),
               {{"best fitness", kColours[0], &l.summary.bands, &GenerationBand::best},
                {"mean fitness", kColours[1], &l.summary.bands, &GenerationBand::mean}});
}

// several experiments: their best fitness side by side
std::string ComparisonChart(const std::vector<Loaded>& all) {
  std::vector<Series> series;
  for (std::size_t e = 0; e < all.size(); ++e) {
    // two folders of one experiment: the folder tells them apart
    bool shared = false;
    for (std::size_t f = 0; f < all.size(); ++f)
      shared = shared || (f != e && all[f].experiment.name == all[e].experiment.name);
    series.push_back({fmt::format("{} ({}){}", all[e].experiment.name, Runs(all[e].runs.size()),
                                  shared ? fmt::format(", {}", all[e].dir) : ""),
                      kColours[e % std::size(kColours)], &all[e].summary.bands, &GenerationBand::best});
  }
  return Chart("best fitness of each experiment", "over generations: mean across runs ± standard error", series);
}


// a folder given twice would be compared with itself
void CheckDistinct(const std::vector<std::string>& dirs) {
  std::vector<fs::path> seen;
  for (const std::string& d : dirs) {
    std::error_code error;
    const fs::path real = fs::weakly_canonical(fs::absolute(d), error);
    for (std::size_t i = 0; i < seen.size(); ++i) {
      if (!error && seen[i] == real) {
        throw InputError(
            fmt::format("{}: is the output folder {} again; give each folder once (a folder compared with itself "
                        "proves nothing)",
                        d, dirs[i]));
      }
    }
    seen.push_back(real);
  }
}

// every file the report writes, checked before any is written
void CheckOutputs(const std::string& html, const std::string& stem, std::size_t experiments) {
  CheckOutputPath(html, "the report");
  for (std::size_t e = 1; e <= experiments; ++e) CheckOutputPath(fmt::format("{}-{}.svg", stem, e), "a chart");
  for (const char* suffix : {"-runs.csv", "-across-runs.csv"}) CheckOutputPath(stem + suffix, "the statistics");
  if (experiments > 1) {
    CheckOutputPath(stem + "-comparison.svg", "a chart");
    CheckOutputPath(stem + "-tests.csv", "the statistics");
  }
}

}  // namespace

std::string WriteReport(const ReportDef& o) {
  CheckDistinct(o.dirs);
  const fs::path html_path(o.out);
  const std::string stem = (html_path.parent_path() / html_path.stem()).string();
  CheckOutputs(o.out, stem, o.dirs.size());
  std::vector<Loaded> all;
  for (const std::string& d : o.dirs) all.push_back(Load(d));
  const std::int64_t budget = Budget(all, o.evaluations, o.equal_evaluations);
  for (Loaded& l : all) Finish(l, budget);

  std::string html =
      "<!doctype html>\n<html><head><meta charset=\"utf-8\"><title>sigel report</title><style>"
      "body{font-family:sans-serif;margin:2em;max-width:1100px}table{border-collapse:collapse;margin:1em 0}"
      "td,th{border:1px solid #ccc;padding:3px 8px;text-align:left}th{background:#f3f3f3}"
      "pre{background:#f8f8f8;padding:1em;overflow:auto}.intron{color:#aaa}</style></head><body>\n";
  html += "<h1>sigel report</h1>\n";
  const std::string cut =
      budget > 0 ? fmt::format("every run cut after the generation in which its evaluations reach {}", budget) : "";
  if (budget > 0) {
    html += fmt::format(
        "<p><b>One budget:</b> every run is cut after the generation in which its evaluations reach {}, so the "
        "figures below compare the experiments on the same number of evaluations.</p>\n",
        budget);
  }

  // parameters side by side
  html += "<h2>Parameters</h2>\n<table><tr><th>key</th>";
  for (const Loaded& l : all) html += fmt::format("<th>{}</th>", Escape(l.experiment.name));
  html += "</tr>\n";
  std::vector<std::vector<std::pair<std::string, std::string>>> params;
  params.reserve(all.size());
  for (const Loaded& l : all) params.push_back(config::ExperimentParameters(l.experiment));
  std::vector<std::string> keys;
  for (const auto& p : params) {
    for (const auto& [k, v] : p) {
      if (std::find(keys.begin(), keys.end(), k) == keys.end()) keys.push_back(k);
    }
  }
  for (const std::string& k : keys) {
    html += fmt::format("<tr><td>{}</td>", Escape(k));
    std::string first;
    bool differ = false;
    std::vector<std::string> values;
    for (const auto& p : params) {
      std::string v;
      for (const auto& [pk, pv] : p) {
        if (pk == k) v = pv;
      }
      values.push_back(v);
      if (values.size() == 1) first = v;
      differ = differ || v != first;
    }
    // values that differ between the experiments stand out
    for (const std::string& v : values)
      html += differ ? "<td><b>" + Escape(v) + "</b></td>" : "<td>" + Escape(v) + "</td>";
    html += "</tr>\n";
  }
  html += "</table>\n";

  std::string csv_runs =
      "experiment,run,generation,best,mean,worst,evaluations,cache_hits,simulated_steps,wall_seconds\n";
  std::string csv_across = "experiment,generation,runs,best_mean,best_se,mean_mean,mean_se\n";
  for (std::size_t e = 0; e < all.size(); ++e) {
    const Loaded& l = all[e];
    html += fmt::format("<h2>{}</h2>\n<p>{}: {} run(s), robot {}, fitness {}</p>\n", Escape(l.experiment.name),
                        Escape(l.dir), l.runs.size(), Escape(l.experiment.robot.model),
                        sim::FitnessName(l.experiment.fitness.function));
    const std::string svg = ExperimentChart(l);
    html += svg;
    const std::string svg_file = fmt::format("{}-{}.svg", stem, e + 1);
    WriteTextFile(svg_file, svg);
    html += fmt::format("<p>Chart also in <code>{}</code>.</p>\n", Escape(svg_file));

    // best per run and when it was first reached
    const FitnessSummary& sum = l.summary;
    html += "<table><tr><th>run</th><th>generations</th><th>best fitness</th><th>reached in generation</th></tr>\n";
    for (std::size_t r = 0; r < l.stats.size(); ++r) {
      for (const evo::GenerationStats& g : l.stats[r]) {
        csv_runs +=
            fmt::format("{},{},{},{:.17g},{:.17g},{:.17g},{},{},{},{:.6f}\n", l.experiment.name, r, g.generation,
                        g.best, g.mean, g.worst, g.evaluations, g.cache_hits, g.simulated_steps, g.wall_seconds);
      }
    }
    for (const RunBest& r : sum.runs) {
      html += fmt::format("<tr><td>{}</td><td>{}</td><td>{:.6f}</td><td>{}</td></tr>\n", r.run, r.generations, r.best,
                          r.reached);
    }
    html += fmt::format("<tr><th>mean ± SE</th><th></th><th>{:.6f} ± {:.6f}</th><th>{:.1f}</th></tr></table>\n",
                        sum.best.mean, sum.best.se, sum.reached_mean);
    html += fmt::format("<p>{}</p>\n", Escape(Cost(sum)));
    for (const GenerationBand& b : sum.bands) {
      csv_across += fmt::format("{},{},{},{:.17g},{:.17g},{:.17g},{:.17g}\n", l.experiment.name, b.generation, b.runs,
                                b.best.mean, b.best.se, b.mean.mean, b.mean.se);
    }

    // the best program, introns greyed
    const vm::EffectiveCode code = vm::AnalyseEffectiveCode(l.best_individual.program, l.experiment.controller);
    html += fmt::format(
        "<h3>Best program</h3><p>run {}, individual {}, fitness {:.6f}, {} lines of which {} effective "
        "(introns in grey)</p>\n<pre>",
        l.best_run, l.best_individual.id, l.best_individual.fitness, l.best_individual.program.size(), code.count);
    for (std::size_t i = 0; i < l.best_individual.program.size(); ++i) {
      const std::string line = Escape(vm::FormatInstruction(l.best_individual.program.code[i]));
      html += code.effective[i] ? line + "\n" : "<span class=\"intron\">" + line + "</span>\n";
    }
    html += "</pre>\n";
  }
  std::string printed;
  for (std::size_t e = 0; e < all.size(); ++e) {
    const FitnessSummary& sum = all[e].summary;
    printed +=
        fmt::format("{}: {} run(s), best {:.4f} ± {:.4f} (mean ± SE), reached in generation {:.1f} on average; {}\n",
                    all[e].experiment.name, sum.runs.size(), sum.best.mean, sum.best.se, sum.reached_mean, Cost(sum));
  }

  // every pair of experiments: is one's best fitness per run higher than the other's?
  std::string csv_tests = "first,second,first_runs,second_runs,first_mean,second_mean,u,p,exact\n";
  if (all.size() > 1) {
    html +=
        "<h2>Comparisons</h2>\n<p>Two-sided Mann-Whitney U test of the best fitness per run (U counts the pairs of "
        "runs in which the first experiment's run is better, a tie counting one half).</p>\n"
        "<table><tr><th>first</th><th>second</th><th>best (mean ± SE)</th><th>U</th><th>p</th><th>higher</th></tr>\n";
  }
  const std::string comparison = all.size() > 1 ? ComparisonChart(all) : "";
  for (std::size_t i = 0; i < all.size(); ++i) {
    for (std::size_t j = i + 1; j < all.size(); ++j) {
      const FitnessSummary& a = all[i].summary;
      const FitnessSummary& b = all[j].summary;
      if (a.runs.empty() || b.runs.empty()) continue;
      const stats::MannWhitneyResult t = stats::MannWhitneyU(a.BestPerRun(), b.BestPerRun());
      const std::string& an = all[i].experiment.name;
      const std::string& bn = all[j].experiment.name;
      const std::string higher = a.best.mean == b.best.mean ? "neither" : a.best.mean > b.best.mean ? an : bn;
      const std::string method = t.exact ? "exact" : "normal approximation";
      html += fmt::format(
          "<tr><td>{}</td><td>{}</td><td>{:.4f} ± {:.4f} vs {:.4f} ± {:.4f}</td><td>{:g}</td><td>{:.4f} ({})</td>"
          "<td>{}</td></tr>\n",
          Escape(an), Escape(bn), a.best.mean, a.best.se, b.best.mean, b.best.se, t.u, t.p, method, Escape(higher));
      printed +=
          fmt::format("{} vs {}: best {:.4f} ± {:.4f} vs {:.4f} ± {:.4f}, U = {:g}, p = {:.4f} ({}); higher: {}\n", an,
                      bn, a.best.mean, a.best.se, b.best.mean, b.best.se, t.u, t.p, method, higher);
      csv_tests += fmt::format("{},{},{},{},{:.17g},{:.17g},{:g},{:.17g},{}\n", an, bn, a.runs.size(), b.runs.size(),
                               a.best.mean, b.best.mean, t.u, t.p, t.exact);
    }
  }
  if (all.size() > 1) {
    html += "</table>\n" + comparison;
    html += fmt::format("<p>Chart also in <code>{}</code>.</p>\n", Escape(stem + "-comparison.svg"));
    WriteTextFile(stem + "-comparison.svg", comparison);
  }
  html += "</body></html>\n";
  WriteTextFile(o.out, html);
  if (all.size() > 1) WriteTextFile(stem + "-tests.csv", csv_tests);
  WriteTextFile(stem + "-runs.csv", csv_runs);
  WriteTextFile(stem + "-across-runs.csv", csv_across);
  std::string said = budget > 0 ? fmt::format("report: {}\n", cut) : "";
  said += printed;
  said += fmt::format("report: {} ({} experiment(s)); charts {}-N.svg{}; statistics {}-runs.csv, {}-across-runs.csv{}\n", o.out,
             all.size(), stem, all.size() > 1 ? fmt::format(" and {}-comparison.svg", stem) : "", stem, stem,
             all.size() > 1 ? fmt::format(", tests {}-tests.csv", stem) : "");
  return said;
}


}  // namespace sigel::report
