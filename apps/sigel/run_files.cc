#include "apps/sigel/run_files.h"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "sigel/common/error.h"
#include "sigel/vm/program_text.h"

namespace sigel::app {

namespace fs = std::filesystem;

namespace {

std::string ReadFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(fmt::format("{}: cannot open", path));
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

evo::Origin ParseOrigin(const std::string& name, const std::string& source, int line) {
  for (evo::Origin o : {evo::Origin::kRandom, evo::Origin::kImport, evo::Origin::kReproduction, evo::Origin::kMutation,
                        evo::Origin::kCrossover}) {
    if (evo::OriginName(o) == name) return o;
  }
  throw InputError(fmt::format("{}:{}: unknown origin '{}'", source, line, name));
}

constexpr const char* kHeader = "# individual:";

}  // namespace

std::string RunDir(const std::string& out, int run) {
  return (fs::path(out) / fmt::format("run-{:03d}", run)).string();
}

void WriteFileAtomically(const std::string& path, const std::string& text) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::trunc);
    out << text;
    out.flush();
    if (!out) throw InputError(fmt::format("{}: cannot write", tmp));
  }
  fs::rename(tmp, path);
}

std::string FormatPopulation(const evo::Population& population, int run, int generation) {
  std::string out =
      fmt::format("# sigel population: run {}, generation {}, {} individuals\n", run, generation, population.size());
  for (std::size_t i = 0; i < population.size(); ++i) {
    const evo::Individual& ind = population[i];
    out += fmt::format("{} slot {} id {} fitness {:.17g} evaluated {} origin {} generation {} parents {} {}\n", kHeader,
                       i, ind.id, ind.fitness, ind.evaluated ? 1 : 0, evo::OriginName(ind.origin), ind.generation,
                       ind.parent1, ind.parent2);
    out += vm::FormatProgram(ind.program);
  }
  return out;
}

evo::Population ParsePopulation(const std::string& text, const std::string& source) {
  evo::Population population;
  std::istringstream in(text);
  std::string line;
  std::string body;
  int line_number = 0;
  int body_start = 0;
  auto finish = [&] {
    if (population.empty()) return;
    // program lines keep their file line numbers in errors
    population.back().program =
        vm::ParseProgram(std::string(static_cast<std::size_t>(body_start), '\n') + body, source);
    body.clear();
  };
  while (std::getline(in, line)) {
    ++line_number;
    if (line.rfind(kHeader, 0) == 0) {
      finish();
      evo::Individual ind;
      std::istringstream h(line.substr(std::string(kHeader).size()));
      std::string k_slot, k_id, k_fit, k_eval, k_origin, k_gen, k_par, origin;
      std::size_t slot = 0;
      int evaluated = 0;
      h >> k_slot >> slot >> k_id >> ind.id >> k_fit >> ind.fitness >> k_eval >> evaluated >> k_origin >> origin >>
          k_gen >> ind.generation >> k_par >> ind.parent1 >> ind.parent2;
      if (!h || k_slot != "slot" || k_id != "id" || k_fit != "fitness" || k_eval != "evaluated" ||
          k_origin != "origin" || k_gen != "generation" || k_par != "parents" || slot != population.size()) {
        throw InputError(fmt::format("{}:{}: malformed individual header", source, line_number));
      }
      ind.evaluated = evaluated != 0;
      ind.origin = ParseOrigin(origin, source, line_number);
      population.push_back(ind);
      body_start = line_number;
      continue;
    }
    if (population.empty()) {
      if (line.empty() || line[0] == '#') continue;
      throw InputError(fmt::format("{}:{}: program text before the first individual header", source, line_number));
    }
    body += line;
    body += '\n';
  }
  finish();
  return population;
}

void WriteStatus(const std::string& path, const RunStatus& s) {
  const nlohmann::json j = {{"run", s.run},
                            {"generation", s.generation},
                            {"generations", s.generations},
                            {"best_fitness", s.best_fitness},
                            {"digest", s.digest},
                            {"finished", s.finished},
                            {"evaluations", s.evaluations},
                            {"wall_seconds", s.wall_seconds},
                            {"busy_seconds", s.busy_seconds}};
  WriteFileAtomically(path, j.dump(2) + "\n");
}

RunStatus ReadStatus(const std::string& path) {
  try {
    const nlohmann::json j = nlohmann::json::parse(ReadFile(path));
    RunStatus s;
    s.run = j.at("run").get<int>();
    s.generation = j.at("generation").get<int>();
    s.generations = j.at("generations").get<int>();
    s.best_fitness = j.at("best_fitness").get<double>();
    s.digest = j.at("digest").get<std::string>();
    s.finished = j.at("finished").get<bool>();
    s.evaluations = j.at("evaluations").get<std::int64_t>();
    s.wall_seconds = j.at("wall_seconds").get<double>();
    s.busy_seconds = j.at("busy_seconds").get<double>();
    return s;
  } catch (const nlohmann::json::exception& e) {
    throw InputError(fmt::format("{}: corrupt run status: {}", path, e.what()));
  }
}

std::string StatsHeader() {
  return "generation,best,mean,worst,evaluations,simulated_steps,wall_seconds,busy_seconds\n";
}

std::string StatsLine(const evo::GenerationStats& s) {
  return fmt::format("{},{:.17g},{:.17g},{:.17g},{},{},{:.6f},{:.6f}\n", s.generation, s.best, s.mean, s.worst,
                     s.evaluations, s.simulated_steps, s.wall_seconds, s.busy_seconds);
}

std::vector<int> ListRuns(const std::string& out) {
  std::vector<int> runs;
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(out, ec)) {
    const std::string name = entry.path().filename().string();
    if (entry.is_directory() && name.rfind("run-", 0) == 0 && fs::exists(entry.path() / "status.json")) {
      runs.push_back(std::stoi(name.substr(4)));
    }
  }
  if (runs.empty()) throw InputError(fmt::format("{}: no runs here (not an output folder of sigel run)", out));
  std::sort(runs.begin(), runs.end());
  return runs;
}

std::vector<vm::Program> ImportPrograms(const std::string& path) {
  std::vector<vm::Program> programs;
  if (!fs::exists(path)) throw InputError(fmt::format("init.import: {}: no such file or folder", path));
  if (!fs::is_directory(path)) {
    programs.push_back(vm::LoadProgramFile(path));
    return programs;
  }
  if (fs::exists(fs::path(path) / "experiment.toml")) {
    evo::Population all;
    for (int run : ListRuns(path)) {
      const std::string file = (fs::path(RunDir(path, run)) / "population.txt").string();
      for (evo::Individual& ind : ParsePopulation(ReadFile(file), file)) all.push_back(std::move(ind));
    }
    std::stable_sort(all.begin(), all.end(), [](const auto& a, const auto& b) { return a.fitness > b.fitness; });
    for (evo::Individual& ind : all) programs.push_back(std::move(ind.program));
    return programs;
  }
  std::vector<std::string> files;
  for (const auto& entry : fs::directory_iterator(path)) {
    if (entry.is_regular_file()) files.push_back(entry.path().string());
  }
  std::sort(files.begin(), files.end());
  for (const std::string& f : files) programs.push_back(vm::LoadProgramFile(f));
  if (programs.empty()) throw InputError(fmt::format("init.import: {}: the folder holds no program files", path));
  return programs;
}

}  // namespace sigel::app
