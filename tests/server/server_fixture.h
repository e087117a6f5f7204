// What the server tests share: a temporary folder, a tiny experiment on a built-in robot (fast
// enough for the suite) and output folders of it made through the engine, as sigel run makes them.
#pragma once

#include <unistd.h>

#include <atomic>
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "sigel/config/experiment.h"
#include "sigel/experiment/output_folder.h"

namespace sigel::server::testing {

namespace fs = std::filesystem;

// two runs of a small population for a few generations, 0.5 s episodes on the hopper
inline constexpr const char* kTinyExperiment = R"(name = "tiny"
seed = 3
runs = 2
[robot]
model = "hopper"
[simulation]
duration = 0.5
[evolution]
population = 8
generations = 4
min_length = 5
max_length = 30
)";

// long enough to be stopped in the middle: kLongerGenerations generations
inline constexpr int kLongerGenerations = 40;
inline constexpr const char* kLongerExperiment = R"(name = "longer"
seed = 5
runs = 1
[robot]
model = "hopper"
settle_time = 0.5
[simulation]
duration = 0.5
[evolution]
population = 12
generations = 40
min_length = 5
max_length = 40
)";

class ServerTest : public ::testing::Test {
 protected:
  ServerTest() {
    static std::atomic<int> counter{0};
    dir_ = fs::temp_directory_path() /
           ("sigel_server_" + std::to_string(::getpid()) + "_" + std::to_string(counter.fetch_add(1)));
    fs::remove_all(dir_);
    fs::create_directories(dir_ / "served");
    fs::create_directories(dir_ / "experiments");
  }
  ~ServerTest() override { fs::remove_all(dir_); }

  std::string Write(const std::string& name, const std::string& text) const {
    const std::string path = (dir_ / name).string();
    std::ofstream(path) << text;
    return path;
  }

  // an output folder under served/ as sigel run leaves it (finished unless `run` is false)
  std::string MakeFolder(const std::string& name, const char* toml = kTinyExperiment, bool run = true) const {
    const std::string source = Write(name + ".toml", toml);
    const std::string out = (dir_ / "served" / name).string();
    experiment::OutputFolder folder =
        experiment::OutputFolder::Create(out, config::LoadExperiment(source), source, false);
    if (run) {
      experiment::Observer quiet;
      experiment::RunLocally(folder, 1, quiet);
    }
    return out;
  }

  fs::path dir_;
};

}  // namespace sigel::server::testing
