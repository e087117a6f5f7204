#include "apps/sigel/progress_observer.h"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <sstream>
#include <string>
#include <string_view>
#include <system_error>

#include <fmt/format.h>

namespace sigel::app {

namespace {

namespace fs = std::filesystem;

// how to call this very binary from the current directory: `sigel` if PATH finds it, a path
// relative to here if it lies below (build/release/sigel), else its absolute path
std::string SelfCommand() {
  std::error_code ec;
  std::string target = fs::read_symlink("/proc/self/exe", ec).string();
  if (ec) return "sigel";
  // a binary rebuilt while it ran is still the command to run
  constexpr std::string_view kDeleted = " (deleted)";
  if (target.ends_with(kDeleted)) target.resize(target.size() - kDeleted.size());
  const fs::path self = target;
  const char* path = std::getenv("PATH");
  std::stringstream dirs(path != nullptr ? path : "");
  for (std::string dir; std::getline(dirs, dir, ':');) {
    if (!dir.empty() && fs::equivalent(fs::path(dir) / "sigel", self, ec)) return "sigel";
  }
  const fs::path here = fs::current_path(ec);
  if (!ec) {
    const fs::path relative = self.lexically_relative(here);
    if (!relative.empty() && *relative.begin() != "..") {
      return relative.has_parent_path() ? relative.string() : "./" + relative.string();
    }
  }
  return self.string();
}

}  // namespace

ProgressObserver::ProgressObserver(const config::Experiment& e, bool quiet)
    : experiment_(e), tty_(::isatty(STDERR_FILENO) != 0), quiet_(quiet) {}

std::string ProgressObserver::Duration(double seconds) {
  const auto s = static_cast<long>(std::lround(seconds));
  if (s >= 3600) return fmt::format("{}h{:02d}m", s / 3600, (s / 60) % 60);
  if (s >= 60) return fmt::format("{}m{:02d}s", s / 60, s % 60);
  return fmt::format("{}s", s);
}

void ProgressObserver::ExperimentStarted(const experiment::ExperimentStart& s) {
  total_ = s.remaining_generations;
  dir_ = s.dir;
  began_ = std::chrono::steady_clock::now();
  fmt::print("experiment {}: {} run(s) x {} generations, population {}, robot {}, {} s episodes, {} workers -> {}\n",
             s.name, s.runs, s.generations, s.population, experiment_.robot.model, s.duration, s.workers, s.dir);
  if (!s.start.empty()) fmt::print("  start: {}\n", s.start);
  std::fflush(stdout);
  if (s.start_warning) fmt::print(stderr, "sigel: warning: robot {}: {}\n", s.robot, s.start);
}

void ProgressObserver::GenerationDone(int run, const evo::GenerationStats& s) {
  ++done_;
  evaluations_ += s.evaluations;
  if (quiet_) return;
  // runs play side by side: rates and the ETA come from the elapsed time, not from the sum of
  // the generations' overlapping wall times
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - began_).count();
  const double rate = elapsed > 0.0 ? static_cast<double>(evaluations_) / elapsed : 0.0;
  const double eta = done_ > 0 ? elapsed / done_ * (total_ - done_) : 0.0;
  const int runs = experiment_.runs;
  const int generations = experiment_.evolution.generations;
  if (tty_) {
    constexpr int kWidth = 24;
    const int filled = total_ > 0 ? std::min(kWidth, done_ * kWidth / total_) : kWidth;
    fmt::print(stderr, "\rrun {}/{} gen {:>4}/{} [{:<{}}] best {:.4f} mean {:.4f}  {:.1f} eval/s  ETA {}   ", run + 1,
               runs, s.generation, generations, std::string(static_cast<std::size_t>(filled), '#'), kWidth, s.best,
               s.mean, rate, Duration(eta));
    if (done_ == total_) fmt::print(stderr, "\n");
  } else {
    fmt::print(
        "run {} generation {}/{}: best {:.6f} mean {:.6f} worst {:.6f}, {} evaluations, {:.1f} eval/s, "
        "ETA {}\n",
        run, s.generation, generations, s.best, s.mean, s.worst, s.evaluations, rate, Duration(eta));
    std::fflush(stdout);
  }
}

void ProgressObserver::ExperimentFinished(const experiment::ExperimentSummary& summary) {
  if (summary.stopped) {
    // runs play side by side: each stopped at its own generation
    std::string where;
    for (const store::RunRecord& r : summary.runs) {
      if (r.finished) continue;
      where += fmt::format("{}run {} after generation {}", where.empty() ? "" : ", ", r.run, r.generation);
    }
    fmt::print(
        "\nstopped: {}; everything up to there is stored.\n"
        "continue with: {} resume {}\n",
        where, SelfCommand(), dir_);
    return;
  }
  const double wall = summary.wall_seconds;
  fmt::print("done in {}: {} evaluations, {:.1f} evaluations/s; {:.2f}% of the time outside evaluation\n",
             Duration(wall), summary.evaluations, wall > 0 ? static_cast<double>(summary.evaluations) / wall : 0.0,
             wall > 0 ? 100.0 * summary.busy_seconds / wall : 0.0);
  fmt::print("evaluation cache: {} of {} evaluations answered without simulating ({:.1f}% hit rate)\n",
             summary.cache_hits, summary.evaluations,
             summary.evaluations > 0
                 ? 100.0 * static_cast<double>(summary.cache_hits) / static_cast<double>(summary.evaluations)
                 : 0.0);
  const sim::FitnessFunction f = experiment_.fitness.function;
  for (const store::RunRecord& r : summary.runs) {
    fmt::print("run {}: best {} {:.4f}{} (digest {})\n", r.run, sim::FitnessName(f), r.best_fitness,
               f == sim::FitnessFunction::kAdaptive ? "" : " m/s", r.digest);
  }
  fmt::print(
      "look at the result:\n  {2} status {0}\n  {2} export {0} --best > best.txt\n"
      "  {2} eval {1} best.txt --experiment {0}/experiment.toml --trajectory walk.json\n"
      "  {2} render {0} --best --out {0}/best.mp4\n",
      dir_, experiment_.robot.model, SelfCommand());
}

}  // namespace sigel::app
