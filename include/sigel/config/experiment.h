// An experiment file (TOML, docs/experiments.md): every parameter of a study, validated once at load.
// Unknown keys and out-of-range values are errors naming the file, line and key.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "sigel/evo/evolution_def.h"
#include "sigel/sim/episode.h"
#include "sigel/sim/fitness.h"
#include "sigel/sim/robot.h"
#include "sigel/vm/controller_def.h"

namespace sigel::config {

// --- sections without a module of their own yet ------------------------------

struct InitDef {
  std::string import;  // a program file, a folder of them, or a run's output folder
  double import_fraction = 0.0;
};

// --- the experiment -----------------------------------------------------------

struct Experiment {
  std::string name = "experiment";
  std::uint64_t seed = 1;
  int runs = 1;
  sim::RobotDef robot;
  sim::SimulationDef simulation;
  vm::ControllerDef controller;
  evo::EvolutionDef evolution;
  // [evolution] cache_entries: the evaluation cache's bound per run (eval/cached_evaluator.h); 0 = off
  int cache_entries = 200'000;
  sim::FitnessDef fitness;
  InitDef init;
};

// parses TOML text; `source` names it in errors ("FILE:LINE: key: message"), which carry the
// source, key, line and column as fields (InputError::site)
Experiment ParseExperiment(const std::string& text, const std::string& source);

// reads a file; relative robot and import paths are taken relative to the file's folder
Experiment LoadExperiment(const std::string& path);

// every parameter as TOML, paths as resolved: ParseExperiment(FormatExperiment(e)) gives e back
std::string FormatExperiment(const Experiment& e);

// every parameter as ("section.key", value), top-level keys first, then each table's in turn,
// keys sorted within a table; for showing experiments side by side
std::vector<std::pair<std::string, std::string>> ExperimentParameters(const Experiment& e);

// the line of "section.key" in experiment text, 0 if it is not there or the text is not TOML
int KeyLine(const std::string& text, const std::string& key);

// checks every value (the key table's ranges, then the rules between keys); throws InputError
// naming `source` and the key. Parse and Load call it.
void Validate(const Experiment& e, const std::string& source);

// how many of the first population are imported programs: init.import_fraction of it, rounded
int ImportCount(const Experiment& e);

// the import fraction that seeds `programs` of a population of `population` (at most all of it)
double ImportFractionFor(std::size_t programs, int population);

}  // namespace sigel::config
