// The terminal's view of a running experiment: a progress bar on a terminal, a plain line per
// generation otherwise, and the closing summary with the commands to look at the result.
#pragma once

#include <chrono>
#include <cstdint>
#include <string>

#include "sigel/config/experiment.h"
#include "sigel/experiment/observer.h"

namespace sigel::app {

class ProgressObserver final : public experiment::Observer {
 public:
  ProgressObserver(const config::Experiment& e, bool quiet);

  void ExperimentStarted(const experiment::ExperimentStart& start) override;
  void GenerationDone(int run, const evo::GenerationStats& stats) override;
  void ExperimentFinished(const experiment::ExperimentSummary& summary) override;

  // 42s, 3m07s, 2h05m
  static std::string Duration(double seconds);

 private:
  const config::Experiment& experiment_;
  bool tty_;
  bool quiet_;
  std::string dir_;
  int total_ = 0;
  int done_ = 0;
  std::int64_t evaluations_ = 0;
  std::chrono::steady_clock::time_point began_;
};

}  // namespace sigel::app
