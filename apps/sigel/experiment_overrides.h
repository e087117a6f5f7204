// The experiment keys a command line may set over the file's (sigel run, sigel check): their
// help is the key table's, and the experiment's own Validate checks them.
#pragma once

#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <string_view>

#include <CLI/CLI.hpp>

#include "sigel/config/experiment.h"

namespace sigel::app {

struct ExperimentOverrides {
  std::optional<int> runs;
  std::optional<int> generations;
  std::optional<int> population;
  std::optional<double> duration;
  std::optional<std::string> seed;  // read by ParseSeed: CLI11 would wrap -1 round to 2^64 - 1

  // --runs, --generations, --population, --duration, --seed
  void AddTo(CLI::App& cmd);
  // the file `path` with these set over it, validated (errors name the file and the overrides)
  config::Experiment Load(const std::string& path) const;
};

// a --seed option: a whole number in 0..max, written in decimal digits only
std::uint64_t ParseSeed(std::string_view text, std::uint64_t max = std::numeric_limits<std::uint64_t>::max());

}  // namespace sigel::app
