// The limits of the key table as probes (a value at each end of a range, and one beyond it),
// each in an experiment file that is valid but for that key: shared by the tests that send them
// through the parser (config) and through the dashboard's check (server).
#pragma once

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "sigel/config/experiment_keys.h"

namespace sigel::config::testing {

struct LimitProbe {
  std::string value;  // as TOML text
  bool accepted = false;
};

inline std::string Number(const KeyDoc& k, double v) {
  const bool integer = k.type == KeyType::kInteger || k.type == KeyType::kWeights;
  return integer ? fmt::format("{}", static_cast<long long>(v)) : fmt::format("{}", v);
}

// the limit is accepted, one beyond is refused (an open end: the end itself is refused, just
// inside it accepted); the seed's top is probed on its own (2^63 is not a TOML integer)
inline std::vector<LimitProbe> LimitProbes(const KeyDoc& k) {
  std::vector<LimitProbe> probes;
  if (!k.range) return probes;
  const bool integer = k.type == KeyType::kInteger || k.type == KeyType::kWeights;
  const KeyRange& r = *k.range;
  // an episode is at least one time step (0.002 s by default)
  const double inside = integer ? 1.0 : k.full() == "simulation.duration" ? 0.002 : std::min(1e-3, (r.hi - r.lo) / 4);
  probes.push_back({Number(k, r.lo_open ? r.lo + inside : r.lo), true});
  probes.push_back({Number(k, r.lo_open ? r.lo : r.lo - 1.0), false});
  if (!std::isinf(r.hi) && k.full() != "seed") {
    probes.push_back({Number(k, r.hi_open ? r.hi - inside : r.hi), true});
    probes.push_back({Number(k, r.hi_open ? r.hi : r.hi + 1.0), false});
  }
  return probes;
}

// the key an error about `k` names: a weight or duration table's, its entry
inline std::string ErrorKey(const KeyDoc& k) {
  return k.type == KeyType::kWeights || k.type == KeyType::kDurations ? k.full() + ".ADD" : k.full();
}

// the rows a limit needs beside it to be valid at all (the rules that tie keys together)
inline std::string ContextFor(const std::string& key, const std::string& import) {
  if (key == "evolution.population") return "[evolution]\ncrossover = 0\nmax_length = 100\nmin_length = 1\n";
  if (key == "evolution.min_length") return "[evolution]\nmax_length = 100000\npopulation = 2\ncrossover = 0\n";
  if (key == "evolution.max_length") return "[evolution]\nmin_length = 1\npopulation = 1000\n";
  if (key == "evolution.tournaments_per_generation") {
    return "[evolution]\npopulation = 1000000\nmax_length = 100\nmin_length = 1\n";
  }
  if (key == "simulation.timestep") return "[simulation]\nduration = 10\n";
  if (key == "init.import_fraction") return fmt::format("[init]\nimport = \"{}\"\n", import);
  return "";
}

// an experiment file with `k` = `value` and its context; the key's row is on line `line`
inline std::string FileWith(const KeyDoc& k, const std::string& value, int& line,
                            const std::string& import = "programs.txt") {
  if (k.type == KeyType::kWeights || k.type == KeyType::kDurations) {
    line = 2;
    return fmt::format("[{}]\nADD = {}\nMOVE = 1\n", k.full(), value);
  }
  const std::string context = ContextFor(k.full(), import);
  const std::string row = fmt::format("{} = {}\n", k.key, value);
  const std::string header = k.section.empty() ? "" : fmt::format("[{}]\n", k.section);
  std::string text;
  // the key goes into its own section, after the context's rows of that section
  if (!header.empty() && context.rfind(header, 0) == 0) {
    text = context + row;
  } else {
    text = k.section.empty() ? row + context : context + header + row;
  }
  const std::size_t at = text.find("\n" + row) == std::string::npos ? 0 : text.find("\n" + row) + 1;
  line = 1 + static_cast<int>(std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(at), '\n'));
  return text;
}

}  // namespace sigel::config::testing
