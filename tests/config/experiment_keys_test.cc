// The table of experiment keys (experiment_keys.h) is the parser's: every key it lists is read,
// every key FormatExperiment writes is listed, and the defaults are a default Experiment's.
#include "sigel/config/experiment_keys.h"

#include <fstream>
#include <limits>
#include <set>
#include <sstream>
#include <string>

#include <cmath>
#include <vector>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "sigel/common/error.h"
#include "sigel/config/experiment.h"
#include "sigel/vm/controller_def.h"
#include "sigel/vm/opcode.h"

namespace sigel::config {
namespace {

std::string Full(const KeyDoc& k) {
  return k.section.empty() ? std::string(k.key) : fmt::format("{}.{}", k.section, k.key);
}

TEST(ExperimentKeys, AreExactlyTheKeysTheParserReadsAndWrites) {
  std::set<std::string> table;
  for (const KeyDoc& k : ExperimentKeys()) EXPECT_TRUE(table.insert(Full(k)).second) << Full(k);
  // durations are written only where set
  Experiment e;
  e.controller.durations[static_cast<std::size_t>(vm::Index(vm::Opcode::kMove))] = 1.0;
  std::set<std::string> written;
  for (const auto& [key, value] : ExperimentParameters(e)) {
    if (key.rfind("controller.instructions.", 0) == 0) {
      written.insert("controller.instructions");
    } else if (key.rfind("controller.durations.", 0) == 0) {
      written.insert("controller.durations");
    } else {
      written.insert(key);
    }
  }
  EXPECT_EQ(table, written);
}

TEST(ExperimentKeys, EveryListedKeyIsAccepted) {
  // a file that sets every key to its default parses (unknown keys would be errors)
  std::string text;
  std::string section;
  for (const auto& [key, value] : ExperimentDefaults()) {
    const std::size_t dot = key.rfind('.');
    const std::string table = dot == std::string::npos ? "" : key.substr(0, dot);
    if (table != section) {
      text += fmt::format("[{}]\n", table);
      section = table;
    }
    const std::string name = key.substr(dot == std::string::npos ? 0 : dot + 1);
    const bool quoted = value.empty() || (value.find_first_not_of("0123456789.-e") != std::string::npos &&
                                          value != "true" && value != "false" && value.front() != '[');
    text += quoted ? fmt::format("{} = \"{}\"\n", name, value) : fmt::format("{} = {}\n", name, value);
  }
  EXPECT_NO_THROW(ParseExperiment(text, "every-key")) << text;
  EXPECT_THROW(ParseExperiment("[robot]\nlegs = 4\n", "unknown"), InputError);
}

TEST(ExperimentKeys, InstructionAndCompatChoicesAreTheTablesNames) {
  // written out in the key table (constexpr text), so held equal to the opcode and profile tables
  for (const KeyDoc& k : ExperimentKeys()) {
    if (k.type == KeyType::kWeights || k.type == KeyType::kDurations) {
      EXPECT_EQ(k.choices, vm::MnemonicList()) << Full(k);
    }
    if (Full(k) == "controller.compat") {
      EXPECT_EQ(k.choices, vm::CompatNames(" "));
    }
  }
}

TEST(ExperimentKeys, ChoicesAreTheParsersNames) {
  for (const KeyDoc& k : ExperimentKeys()) {
    if (k.choices.empty() || k.type == KeyType::kWeights || k.type == KeyType::kDurations) continue;
    std::string words(k.choices);
    std::size_t start = 0;
    while (start < words.size()) {
      std::size_t end = words.find(' ', start);
      if (end == std::string::npos) end = words.size();
      const std::string choice = words.substr(start, end - start);
      const std::string text = fmt::format("[{}]\n{} = \"{}\"\n", k.section, k.key, choice);
      EXPECT_NO_THROW(ParseExperiment(text, "choice")) << Full(k) << " = " << choice;
      start = end + 1;
    }
  }
}

// the rows a limit needs beside it to be valid at all (the rules that tie keys together)
std::string ContextFor(const std::string& key) {
  if (key == "evolution.population") return "[evolution]\ncrossover = 0\nmax_length = 100\nmin_length = 1\n";
  if (key == "evolution.min_length") return "[evolution]\nmax_length = 100000\npopulation = 2\ncrossover = 0\n";
  if (key == "evolution.max_length") return "[evolution]\nmin_length = 1\npopulation = 1000\n";
  if (key == "evolution.tournaments_per_generation") return "[evolution]\npopulation = 1000000\nmax_length = 100\nmin_length = 1\n";
  if (key == "simulation.timestep") return "[simulation]\nduration = 10\n";
  if (key == "init.import_fraction") return "[init]\nimport = \"programs.txt\"\n";
  return "";
}

// one key set to `value` (as TOML text) in a file with its context; the file's error or ""
std::string FileWith(const KeyDoc& k, const std::string& value, std::string& error_key) {
  std::string text;
  if (k.type == KeyType::kWeights || k.type == KeyType::kDurations) {
    text = fmt::format("[{}]\nADD = {}\nMOVE = 1\n", k.full(), value);
  } else {
    std::string context = ContextFor(k.full());
    const std::string row = fmt::format("{} = {}\n", k.key, value);
    const std::string header = k.section.empty() ? "" : fmt::format("[{}]\n", k.section);
    // the key goes into its own section, after the context's rows of that section
    if (!header.empty() && context.rfind(header, 0) == 0) {
      text = context + row;
    } else {
      text = (k.section.empty() ? row + context : context + header + row);
    }
  }
  error_key.clear();
  try {
    ParseExperiment(text, "limits.toml");
  } catch (const InputError& e) {
    error_key = e.key();
    return e.what();
  }
  return "";
}

std::string Number(const KeyDoc& k, double v) {
  const bool integer = k.type == KeyType::kInteger || k.type == KeyType::kWeights;
  return integer ? fmt::format("{}", static_cast<long long>(v)) : fmt::format("{}", v);
}

// every range of the table holds at both ends in a file: the limit is accepted, one beyond is
// refused naming the key and its line (an open end: the end itself is refused, just inside it
// accepted)
TEST(ExperimentKeys, EveryLimitHoldsThroughTheFile) {
  int checked = 0;
  for (const KeyDoc& k : ExperimentKeys()) {
    if (!k.range) continue;
    const bool integer = k.type == KeyType::kInteger || k.type == KeyType::kWeights;
    const double step = 1.0;
    const KeyRange& r = *k.range;
    std::vector<std::pair<double, bool>> probes;  // value, accepted
    // just inside an open end; an episode is at least one time step (0.002 s by default)
    const double inside = integer ? 1.0 : k.full() == "simulation.duration" ? 0.002 : std::min(1e-3, (r.hi - r.lo) / 4);
    probes.emplace_back(r.lo_open ? r.lo + inside : r.lo, true);
    probes.emplace_back(r.lo_open ? r.lo : r.lo - step, false);
    if (!std::isinf(r.hi) && k.full() != "seed") {
      probes.emplace_back(r.hi_open ? r.hi - inside : r.hi, true);
      probes.emplace_back(r.hi_open ? r.hi : r.hi + step, false);
    }
    for (const auto& [value, accepted] : probes) {
      std::string key;
      const std::string error = FileWith(k, Number(k, value), key);
      if (accepted) {
        EXPECT_EQ(error, "") << k.full() << " = " << Number(k, value);
      } else {
        const std::string expected = k.type == KeyType::kWeights || k.type == KeyType::kDurations
                                         ? k.full() + ".ADD"
                                         : k.full();
        EXPECT_EQ(key, expected) << k.full() << " = " << Number(k, value) << ": " << error;
        EXPECT_NE(error.find(fmt::format("{}: = {}", expected, Number(k, value))), std::string::npos)
            << k.full() << ": " << error;
        EXPECT_EQ(error.rfind("limits.toml:", 0), 0u) << error;
      }
      ++checked;
    }
  }
  EXPECT_GT(checked, 80);
  // the seed's top: 2^63 - 1 is a seed, one more is not a TOML integer
  std::string key;
  EXPECT_EQ(FileWith(FindKey("seed"), "9223372036854775807", key), "");
  EXPECT_NE(FileWith(FindKey("seed"), "9223372036854775808", key).find("out of the range of a 64-bit integer"),
            std::string::npos);
}

TEST(ExperimentKeys, DocsTableIsTheKeyTable) {
  std::ifstream in(std::string(SIGEL_SOURCE_DIR) + "/docs/experiments.md");
  std::stringstream text;
  text << in.rdbuf();
  const std::string doc = text.str();
  const std::string begin = "<!-- sigel keys: begin -->\n";
  const std::size_t from = doc.find(begin);
  const std::size_t to = doc.find("<!-- sigel keys: end -->");
  ASSERT_NE(from, std::string::npos);
  ASSERT_NE(to, std::string::npos);
  EXPECT_EQ(doc.substr(from + begin.size(), to - from - begin.size()), KeysMarkdown())
      << "rerun `sigel keys` into docs/experiments.md";
}

}  // namespace
}  // namespace sigel::config
