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
#include "tests/config/key_limits.h"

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
      EXPECT_EQ(k.choices, vm::kCompats.Join(" "));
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

// one key set to `value` in a file with its context; the file's error or "", the key it names
std::string ParseWith(const KeyDoc& k, const std::string& value, std::string& error_key) {
  int line = 0;
  const std::string text = testing::FileWith(k, value, line);
  error_key.clear();
  try {
    ParseExperiment(text, "limits.toml");
  } catch (const InputError& e) {
    error_key = e.key();
    return e.what();
  }
  return "";
}

// every range of the table holds at both ends in a file: the limit is accepted, one beyond is
// refused naming the key and its line
TEST(ExperimentKeys, EveryLimitHoldsThroughTheFile) {
  int checked = 0;
  for (const KeyDoc& k : ExperimentKeys()) {
    for (const testing::LimitProbe& p : testing::LimitProbes(k)) {
      std::string key;
      const std::string error = ParseWith(k, p.value, key);
      if (p.accepted) {
        EXPECT_EQ(error, "") << k.full() << " = " << p.value;
      } else {
        const std::string expected = testing::ErrorKey(k);
        EXPECT_EQ(key, expected) << k.full() << " = " << p.value << ": " << error;
        EXPECT_NE(error.find(fmt::format("{}: = {}", expected, p.value)), std::string::npos) << k.full() << ": " << error;
        EXPECT_EQ(error.rfind("limits.toml:", 0), 0u) << error;
      }
      ++checked;
    }
  }
  EXPECT_GT(checked, 80);
  // the seed's top: 2^63 - 1 is a seed, one more is not a TOML integer
  std::string key;
  EXPECT_EQ(ParseWith(FindKey("seed"), "9223372036854775807", key), "");
  EXPECT_NE(ParseWith(FindKey("seed"), "9223372036854775808", key).find("out of the range of a 64-bit integer"),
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
