// What sigel eval and sigel render run: a robot and a program file (with an optional experiment
// file for every other parameter), or with --best the best individual of an output folder under
// the folder's own experiment.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include <CLI/CLI.hpp>

#include "sigel/config/experiment.h"
#include "sigel/vm/program.h"

namespace sigel::app {

struct SubjectOptions {
  std::string target;      // a robot, or with best an output folder
  std::string program;     // program text file (not with best)
  std::string experiment;  // experiment file (not with best)
  bool best = false;
  std::optional<int> run;  // with best: the best of this run only
};

struct Subject {
  config::Experiment experiment;  // not yet validated: the command may still change it
  vm::Program program;
  std::string what;                      // "program FILE (N lines)" or "best of DIR: run R, ..."
  std::optional<double> stored_fitness;  // with best: the fitness the store holds
  int run = -1, generation = -1;         // with best: where the individual is
  std::int64_t individual = -1;          // with best: its id in the store
  std::string source;                    // what Validate names: the experiment file, or "command line"
};

// TARGET, PROGRAM, --best, --run and --experiment; verb says what --best does ("evaluate")
void AddSubjectOptions(CLI::App& cmd, SubjectOptions& o, const char* verb);

// command: "eval" or "render", for the messages; throws InputError on a wrong combination
Subject LoadSubject(const SubjectOptions& o, const char* command);

}  // namespace sigel::app
