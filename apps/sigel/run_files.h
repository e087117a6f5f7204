// The output folder of `sigel run`, in plain files until the SQLite store replaces it:
//   DIR/experiment.toml        the experiment as given
//   DIR/run-NNN/stats.csv      one line per generation
//   DIR/run-NNN/population.txt every slot: a "# individual:" header, then its program
//   DIR/run-NNN/status.json    generation reached, best fitness, population digest
// Every file is written to a temporary name and renamed, so a reader never sees half a file.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "sigel/evo/evolution.h"
#include "sigel/evo/individual.h"

namespace sigel::app {

struct RunStatus {
  int run = 0;
  int generation = 0;
  int generations = 0;
  double best_fitness = 0.0;
  std::string digest;
  bool finished = false;
  std::int64_t evaluations = 0;
  double wall_seconds = 0.0;
  double busy_seconds = 0.0;
};

std::string RunDir(const std::string& out, int run);

void WriteFileAtomically(const std::string& path, const std::string& text);

std::string FormatPopulation(const evo::Population& population, int run, int generation);
// parses a population file; throws InputError naming the file and line
evo::Population ParsePopulation(const std::string& text, const std::string& source);

void WriteStatus(const std::string& path, const RunStatus& status);
RunStatus ReadStatus(const std::string& path);

std::string StatsHeader();
std::string StatsLine(const evo::GenerationStats& s);

// the runs found in an output folder, in order; throws InputError if there are none
std::vector<int> ListRuns(const std::string& out);

// programs to seed a population with: a program file, a folder of program files (sorted by name),
// or a sigel output folder (every run's population, best first)
std::vector<vm::Program> ImportPrograms(const std::string& path);

}  // namespace sigel::app
