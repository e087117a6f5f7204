#include "apps/sigel/experiment_overrides.h"

#include <charconv>
#include <limits>
#include <string_view>
#include <system_error>

#include <fmt/format.h>

#include "sigel/common/error.h"
#include "sigel/config/experiment_keys.h"

namespace sigel::app {

void ExperimentOverrides::AddTo(CLI::App& cmd) {
  const auto help = [](std::string_view key) {
    const config::KeyDoc& k = config::FindKey(key);
    return "override " + k.full() + ": " + k.Help();
  };
  cmd.add_option("--runs", runs, help("runs"));
  cmd.add_option("--generations", generations, help("evolution.generations"));
  cmd.add_option("--population", population, help("evolution.population") + " (population x max_length at most 1e8 lines)");
  cmd.add_option("--duration", duration, help("simulation.duration") + " (at most 5e7 steps)");
  cmd.add_option("--seed", seed, help("seed"));
}

config::Experiment ExperimentOverrides::Load(const std::string& path) const {
  config::Experiment e = config::LoadExperiment(path);
  if (!runs && !generations && !population && !duration && !seed) return e;
  if (runs) e.runs = *runs;
  if (generations) e.evolution.generations = *generations;
  if (population) e.evolution.population = *population;
  if (duration) e.simulation.duration = *duration;
  // an experiment's seed is a TOML integer: 0..2^63 - 1
  if (seed) e.seed = ParseSeed(*seed, std::numeric_limits<std::int64_t>::max());
  config::Validate(e, path + " with the command-line overrides");
  return e;
}

std::uint64_t ParseSeed(std::string_view text, std::uint64_t max) {
  std::uint64_t seed = 0;
  const char* end = text.data() + text.size();
  const auto [stop, error] = std::from_chars(text.data(), end, seed);
  if (text.empty() || error != std::errc() || stop != end || seed > max) {
    throw InputError(fmt::format("--seed {}: must be an integer in 0..{}", text, max));
  }
  return seed;
}

}  // namespace sigel::app
