#include "sigel/server/api.h"

#include <stdlib.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <chrono>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <unordered_set>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "sigel/common/error.h"
#include "sigel/common/json_text.h"
#include "sigel/common/text_file.h"
#include "sigel/config/experiment.h"
#include "sigel/config/experiment_keys.h"
#include "sigel/eval/thread_evaluator.h"
#include "sigel/experiment/experiment_check.h"
#include "sigel/render/offscreen_context.h"
#include "sigel/render/video_renderer.h"
#include "sigel/report/fitness_summary.h"
#include "sigel/server/api_error.h"
#include "src/server/robot_checks.h"
#include "sigel/server/experiment_values.h"
#include "sigel/server/scene_export.h"
#include "sigel/sim/episode.h"
#include "sigel/sim/fitness.h"
#include "sigel/sim/robot.h"
#include "sigel/sim/trajectory.h"
#include "sigel/vm/decoded_program.h"
#include "sigel/vm/effective_code.h"
#include "sigel/vm/opcode.h"
#include "sigel/vm/program_text.h"

namespace sigel::server {

using nlohmann::json;

std::string ErrorBody(const std::string& message, const std::string& field, int line) {
  json j = {{"error", message}};
  if (!field.empty()) j["field"] = field;
  if (line > 0) j["line"] = line;
  return JsonText(j);
}

namespace {

// --- small helpers ---------------------------------------------------------------

ApiResponse Json(const json& j, int status = 200) { return {status, "application/json", JsonText(j), {}}; }

std::vector<std::string> Split(std::string_view path) {
  std::vector<std::string> out;
  std::size_t start = 0;
  while (start < path.size()) {
    std::size_t end = path.find('/', start);
    if (end == std::string_view::npos) end = path.size();
    if (end > start) out.emplace_back(path.substr(start, end - start));
    start = end + 1;
  }
  return out;
}

template <class T>
std::optional<T> ParseNumber(std::string_view text) {
  T v{};
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (ec != std::errc() || end != text.data() + text.size()) return std::nullopt;
  return v;
}

std::optional<double> ParseDouble(const std::string& text) {
  try {
    std::size_t used = 0;
    const double v = std::stod(text, &used);
    if (used != text.size() || !std::isfinite(v)) return std::nullopt;
    return v;
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

// a 405 that says which method the path takes (the Allow header)
class MethodError : public ApiError {
 public:
  MethodError(const std::string& message, std::string allow) : ApiError(405, message), allow_(std::move(allow)) {}
  const std::string& allow() const { return allow_; }

 private:
  std::string allow_;
};

void RequireMethod(const ApiRequest& r, std::string_view method) {
  if (r.method != method)
    throw MethodError(fmt::format("{} {}: use {}", r.method, r.path, method), std::string(method));
}

json ParseBody(const ApiRequest& r, bool may_be_empty) {
  if (r.body.empty() && may_be_empty) return json::object();
  json j;
  try {
    // nesting is refused beyond a fixed depth, before it costs memory or stack
    j = json::parse(r.body, [](int depth, json::parse_event_t /*event*/, json& /*parsed*/) {
      if (depth > kMaxBodyNesting) {
        throw ApiError(400, fmt::format("the body nests arrays and objects deeper than {} levels", kMaxBodyNesting));
      }
      return true;
    });
  } catch (const json::exception& e) {
    // a syntax error, or a number beyond double's range (1e999: out_of_range, not parse_error)
    throw ApiError(400, fmt::format("malformed JSON: {}", e.what()));
  }
  if (!j.is_object()) throw ApiError(400, "the body must be a JSON object");
  return j;
}

std::string StringField(const json& j, const char* key, bool required) {
  if (!j.contains(key)) {
    if (required) throw ApiError(400, fmt::format("missing \"{}\"", key), key);
    return "";
  }
  if (!j.at(key).is_string()) throw ApiError(400, fmt::format("\"{}\" must be a string", key), key);
  return j.at(key).get<std::string>();
}

// an optional integer field in [lo, hi], 0 when absent; 400 naming it otherwise (a number too
// large for int64 or a float is refused, never truncated)
std::int64_t IntegerField(const json& j, const char* key, std::int64_t lo, std::int64_t hi, std::string_view note) {
  if (!j.contains(key)) return 0;
  const json& v = j.at(key);
  // JSON reads a positive integer as unsigned: above int64's range it is out of any range here
  const bool integer = v.is_number_integer() &&
                       (!v.is_number_unsigned() || v.get<std::uint64_t>() <= static_cast<std::uint64_t>(hi));
  const std::int64_t n = integer ? v.get<std::int64_t>() : 0;
  if (!integer || n < lo || n > hi) {
    throw ApiError(400, fmt::format("\"{}\" must be an integer from {} to {} ({})", key, lo, hi, note), key);
  }
  return n;
}

json Nullable(bool present, double v) { return present ? json(v) : json(nullptr); }

std::string OriginText(evo::Origin o) {
  // the contract's word for an imported individual
  return o == evo::Origin::kImport ? "imported" : std::string(evo::OriginName(o));
}

json Parents(const evo::Individual& ind) {
  json p = json::array();
  if (ind.parent1 != evo::kNoParent) p.push_back(ind.parent1);
  if (ind.parent2 != evo::kNoParent) p.push_back(ind.parent2);
  return p;
}

// --- errors of the experiment parser as field and line --------------------------

// the error's own fields: no text is read back
ApiError ExperimentError(const InputError& e) { return ApiError(400, e.what(), e.key(), e.line()); }

config::Experiment ParseChecked(const std::string& text) {
  try {
    return config::ParseExperiment(text, "experiment");
  } catch (const InputError& e) {
    throw ExperimentError(e);
  }
}

// the text line of instruction `index` (0-based) of a program text
int InstructionLine(const std::string& text, std::size_t index) {
  std::size_t seen = 0;
  int number = 0;
  std::size_t start = 0;
  while (start <= text.size()) {
    std::size_t end = text.find('\n', start);
    if (end == std::string::npos) end = text.size();
    std::string line = text.substr(start, end - start);
    ++number;
    const std::size_t hash = line.find('#');
    if (hash != std::string::npos) line.resize(hash);
    if (line.find_first_not_of(" \t\r") != std::string::npos) {
      if (seen == index) return number;
      ++seen;
    }
    start = end + 1;
  }
  return 0;
}

// a program text (one program, or SIGEL's PROGRAM BEGIN blocks, read by the controller's profile)
// checked against a controller (its instructions allowed); 400 with the line
std::vector<vm::Program> CheckedPrograms(const std::string& text, const vm::ControllerDef& controller, bool decode,
                                         const std::string& field) {
  std::vector<vm::Program> programs;
  try {
    programs = vm::ParsePrograms(text, "program", controller);
  } catch (const vm::EmptyProgramError&) {
    throw ApiError(400, "the program has no instructions", field);
  } catch (const ParseError& e) {
    throw ApiError(400, e.what(), field, e.line());
  }
  for (std::size_t i = 0; i < programs.size() && decode; ++i) {
    try {
      vm::Decode(programs[i], controller);
    } catch (const InputError& e) {
      const std::string message = programs.size() > 1 ? fmt::format("program {}: {}", i + 1, e.what()) : e.what();
      // Decode's line is the instruction's number; the text line is found by counting
      const int line = programs.size() == 1 && e.line() > 0
                           ? InstructionLine(text, static_cast<std::size_t>(e.line() - 1))
                           : 0;
      throw ApiError(400, message, field, line);
    }
  }
  return programs;
}

// --- experiments ------------------------------------------------------------------

struct RunView {
  store::RunRecord record;
  std::vector<evo::GenerationStats> stats;
};

struct ExperimentView {
  config::Experiment experiment;
  store::ExperimentRecord record;
  std::vector<RunView> runs;
  Status status = Status::kNew;
};

ExperimentView View(const ServedExperiment& x, bool with_record) {
  ExperimentView v;
  v.status = x.CurrentStatus();
  x.Read([&](const experiment::OutputFolder& f) {
    v.experiment = f.experiment();
    if (with_record) v.record = f.store().Experiment();
    for (const store::RunRecord& r : f.Runs()) v.runs.push_back({r, f.Stats(r.run)});
    return 0;
  });
  return v;
}

// remaining generations times the mean time of the last few
std::optional<double> RunEta(const RunView& r, Status status) {
  if (status != Status::kRunning || r.record.finished || r.stats.empty()) return std::nullopt;
  const std::size_t n = std::min<std::size_t>(5, r.stats.size());
  double sum = 0.0;
  for (std::size_t i = r.stats.size() - n; i < r.stats.size(); ++i) sum += r.stats[i].wall_seconds;
  return std::max(0, r.record.generations - r.record.generation) * (sum / static_cast<double>(n));
}

Status RunStatus(const store::RunRecord& r, Status experiment) {
  if (r.finished) return Status::kFinished;
  if (experiment == Status::kRunning) return Status::kRunning;
  return r.generation < 0 ? Status::kNew : Status::kStopped;
}

json Summary(const ServedExperiment& x, const ExperimentView& v) {
  int least = std::numeric_limits<int>::max();
  std::optional<double> best;
  std::optional<double> eta;
  for (const RunView& r : v.runs) {
    least = std::min(least, r.record.generation);
    if (r.record.generation >= 0) best = std::max(best.value_or(r.record.best_fitness), r.record.best_fitness);
    if (const auto e = RunEta(r, v.status)) eta = std::max(eta.value_or(0.0), *e);
  }
  if (v.runs.empty()) least = -1;
  return {{"id", x.id()},
          {"name", v.experiment.name},
          {"dir", x.dir()},
          {"robot", v.experiment.robot.model},
          {"status", std::string(StatusName(v.status))},
          {"runs", v.experiment.runs},
          {"generations", v.experiment.evolution.generations},
          {"generation", least},
          {"best", best ? json(*best) : json(nullptr)},
          {"eta_s", eta ? json(*eta) : json(nullptr)},
          {"writable", x.writable()}};
}

json Detail(const ServedExperiment& x) {
  const ExperimentView v = View(x, true);
  json j = Summary(x, v);
  j["source"] = v.record.given;
  j["resolved"] = v.record.resolved;
  json runs = json::array();
  for (const RunView& r : v.runs) {
    const auto eta = RunEta(r, v.status);
    const bool stored = r.record.generation >= 0;
    runs.push_back({{"run", r.record.run},
                    // a 64-bit seed as a string: a JSON number loses its digits past 2^53 in JavaScript
                    {"seed", std::to_string(r.record.seed)},
                    {"status", std::string(StatusName(RunStatus(r.record, v.status)))},
                    {"generation", r.record.generation},
                    {"generations", r.record.generations},
                    {"best", Nullable(stored, r.record.best_fitness)},
                    {"mean", Nullable(!r.stats.empty(), r.stats.empty() ? 0.0 : r.stats.back().mean)},
                    {"evaluations", r.record.evaluations},
                    {"cache_hits", r.record.cache_hits},
                    {"digest", r.record.digest},
                    {"eta_s", eta ? json(*eta) : json(nullptr)}});
  }
  j["runs"] = runs;
  const std::string error = x.last_error();
  if (!error.empty()) j["error"] = error;
  return j;
}

json Stats(const ServedExperiment& x) {
  const ExperimentView v = View(x, false);
  json runs = json::array();
  std::vector<std::vector<evo::GenerationStats>> per_run;
  for (const RunView& r : v.runs) {
    json points = json::array();
    for (const evo::GenerationStats& s : r.stats) {
      points.push_back(
          {{"generation", s.generation}, {"best", s.best}, {"mean", s.mean}, {"evaluations", s.evaluations}});
    }
    runs.push_back({{"run", r.record.run}, {"points", points}});
    per_run.push_back(r.stats);
  }
  json summary = json::array();
  for (const report::GenerationBand& b : report::Summarise(per_run).bands) {
    summary.push_back({{"generation", b.generation},
                       {"n", b.runs},
                       {"best_mean", b.best.mean},
                       {"best_se", b.best.se},
                       {"mean_mean", b.mean.mean},
                       {"mean_se", b.mean.se}});
  }
  return {{"runs", runs}, {"summary", summary}};
}

// --- populations and individuals ----------------------------------------------------

int RunIndex(const ServedExperiment& x, const std::string& text) {
  const auto run = ParseNumber<int>(text);
  const int runs = x.Read([](const experiment::OutputFolder& f) { return static_cast<int>(f.Runs().size()); });
  if (!run || *run < 0 || *run >= runs) throw ApiError(404, fmt::format("experiment {} has no run {}", x.id(), text));
  return *run;
}

json Population(const ServedExperiment& x, int run, const ApiRequest& r) {
  std::optional<int> generation;
  if (auto it = r.query.find("generation"); it != r.query.end() && !it->second.empty()) {
    generation = ParseNumber<int>(it->second);
    if (!generation) throw ApiError(400, fmt::format("generation={}: expected an integer", it->second), "generation");
  }
  const std::string sort = r.query.count("sort") != 0 ? r.query.at("sort") : "slot";
  static const std::set<std::string> kSorts = {"slot", "fitness", "length", "effective_length", "age"};
  if (kSorts.count(sort) == 0) {
    throw ApiError(400, fmt::format("sort={}: one of slot, fitness, length, effective_length, age", sort), "sort");
  }
  const std::string order = r.query.count("order") != 0 ? r.query.at("order") : "asc";
  if (order != "asc" && order != "desc") throw ApiError(400, fmt::format("order={}: asc or desc", order), "order");

  std::vector<int> stored;
  evo::Population population;
  vm::ControllerDef controller;
  x.Read([&](const experiment::OutputFolder& f) {
    controller = f.experiment().controller;
    for (const evo::GenerationStats& s : f.Stats(run)) stored.push_back(s.generation);
    if (stored.empty()) throw ApiError(404, fmt::format("run {} of {} has no stored generation yet", run, x.id()));
    if (!generation) generation = stored.back();
    if (!std::binary_search(stored.begin(), stored.end(), *generation)) {
      throw ApiError(404, fmt::format("run {} of {} has no generation {}", run, x.id(), *generation));
    }
    population = f.Population(run, *generation);
    return 0;
  });
  struct Row {
    std::size_t slot;
    const evo::Individual* ind;
    std::size_t effective;
    int age;
  };
  std::vector<Row> rows;
  for (std::size_t i = 0; i < population.size(); ++i) {
    const evo::Individual& ind = population[i];
    rows.push_back({i, &ind, vm::AnalyseEffectiveCode(ind.program, controller).count, *generation - ind.generation});
  }
  auto key = [&sort](const Row& row) -> double {
    if (sort == "fitness") return row.ind->fitness;
    if (sort == "length") return static_cast<double>(row.ind->program.size());
    if (sort == "effective_length") return static_cast<double>(row.effective);
    if (sort == "age") return row.age;
    return static_cast<double>(row.slot);
  };
  // equal keys keep slot order either way
  std::stable_sort(rows.begin(), rows.end(),
                   [&](const Row& a, const Row& b) { return order == "asc" ? key(a) < key(b) : key(a) > key(b); });
  json individuals = json::array();
  for (const Row& row : rows) {
    individuals.push_back({{"slot", row.slot},
                           {"id", row.ind->id},
                           {"fitness", row.ind->fitness},
                           {"length", row.ind->program.size()},
                           {"effective_length", row.effective},
                           {"age", row.age},
                           {"origin", OriginText(row.ind->origin)},
                           {"parents", Parents(*row.ind)}});
  }
  return {{"run", run}, {"generation", *generation}, {"generations", stored}, {"individuals", individuals}};
}

std::uint64_t IndividualId(const std::string& text) {
  const auto id = ParseNumber<std::uint64_t>(text);
  if (!id || *id == 0) throw ApiError(404, fmt::format("no individual {}", text));
  return *id;
}

evo::Individual FindIndividual(const ServedExperiment& x, int run, std::uint64_t id) {
  std::optional<evo::Individual> ind =
      x.Read([&](const experiment::OutputFolder& f) { return f.store().FindIndividual(run, id); });
  if (!ind) throw ApiError(404, fmt::format("run {} of {} has no individual {}", run, x.id(), id));
  return *ind;
}

json Individual(const ServedExperiment& x, int run, std::uint64_t id) {
  // every ancestor once, back to the initial population; bounded for very long runs
  constexpr std::size_t kMaxLineage = 100'000;
  evo::Individual ind;
  json lineage = json::array();
  json history = json::array();
  vm::ControllerDef controller;
  x.Read([&](const experiment::OutputFolder& f) {
    controller = f.experiment().controller;
    std::optional<evo::Individual> found = f.store().FindIndividual(run, id);
    if (!found) throw ApiError(404, fmt::format("run {} of {} has no individual {}", run, x.id(), id));
    ind = std::move(*found);
    std::vector<std::uint64_t> queue;
    std::unordered_set<std::uint64_t> seen;
    for (std::uint64_t p : {ind.parent1, ind.parent2}) {
      if (p != evo::kNoParent && seen.insert(p).second) queue.push_back(p);
    }
    for (std::size_t i = 0; i < queue.size() && lineage.size() < kMaxLineage; ++i) {
      const std::optional<evo::Individual> a = f.store().FindIndividual(run, queue[i], false);
      if (!a) continue;
      lineage.push_back({{"id", a->id},
                         {"generation", a->generation},
                         {"fitness", a->fitness},
                         {"origin", OriginText(a->origin)},
                         {"parents", Parents(*a)}});
      for (std::uint64_t p : {a->parent1, a->parent2}) {
        if (p != evo::kNoParent && seen.insert(p).second) queue.push_back(p);
      }
    }
    for (const evo::GenerationStats& s : f.Stats(run))
      history.push_back({{"generation", s.generation}, {"fitness", s.best}});
    return 0;
  });
  const vm::EffectiveCode effective = vm::AnalyseEffectiveCode(ind.program, controller);
  json program = json::array();
  for (std::size_t i = 0; i < ind.program.size(); ++i) {
    program.push_back({{"index", i},
                       {"text", vm::FormatInstruction(ind.program.code[i])},
                       {"effective", bool(effective.effective[i])}});
  }
  return {{"id", ind.id},
          {"fitness", ind.fitness},
          {"length", ind.program.size()},
          {"effective_length", effective.count},
          {"origin", OriginText(ind.origin)},
          {"parents", Parents(ind)},
          {"generation", ind.generation},
          {"program", program},
          {"lineage", lineage},
          {"history", history}};
}

ApiResponse ProgramFile(const ServedExperiment& x, int run, std::uint64_t id) {
  const evo::Individual ind = FindIndividual(x, run, id);
  const std::string name = x.Read([](const experiment::OutputFolder& f) { return f.experiment().name; });
  ApiResponse r;
  r.content_type = "text/plain; charset=utf-8";
  r.body = fmt::format(
               "# sigel program: experiment {}, run {}, individual {}, fitness {:.17g}, made in generation {} by {}\n",
               x.id(), run, id, ind.fitness, ind.generation, evo::OriginName(ind.origin)) +
           vm::FormatProgram(ind.program);
  std::string file = fmt::format("{}-run-{}-{}.txt", name, run, id);
  for (char& c : file) {
    if (c == '"' || c == '\\' || c == '/' || static_cast<unsigned char>(c) < 0x20) c = '_';
  }
  r.headers["Content-Disposition"] = fmt::format("attachment; filename=\"{}\"", file);
  return r;
}

double QueryNumber(const ApiRequest& r, const char* key, double fallback, double lo_exclusive, double hi) {
  auto it = r.query.find(key);
  if (it == r.query.end() || it->second.empty()) return fallback;
  const auto v = ParseDouble(it->second);
  if (!v || *v <= lo_exclusive || *v > hi) {
    throw ApiError(400, fmt::format("{}={}: must be a number in ({}, {}]", key, it->second, lo_exclusive, hi), key);
  }
  return *v;
}

json Replay(const ServedExperiment& x, int run, std::uint64_t id, const ApiRequest& r) {
  const evo::Individual ind = FindIndividual(x, run, id);
  const config::Experiment e = x.Read([](const experiment::OutputFolder& f) { return f.experiment(); });
  const double duration =
      QueryNumber(r, "duration", std::min(e.simulation.duration, kMaxReplaySeconds), 0.0, kMaxReplaySeconds);
  const double fps = QueryNumber(r, "fps", kDefaultReplayFps, 0.0, kMaxReplayFps);
  std::shared_ptr<const sim::Robot> robot;
  try {
    robot = x.Robot();
  } catch (const InputError& error) {
    throw ApiError(400, fmt::format("cannot load the experiment's robot: {}", error.what()), "robot.model");
  }
  sim::SimulationDef simulation = e.simulation;
  simulation.duration = duration;
  const auto [result, trajectory] =
      sim::RecordEpisode(*robot, vm::Decode(ind.program, e.controller), simulation, e.fitness, fps, true);
  return {{"robot", robot->name()},
          {"timestep", robot->timestep()},
          {"torso", robot->torso() - 1},
          {"result",
           {{"fitness", result.fitness},
            {"distance", result.distance},
            {"end_reason", std::string(sim::EndReasonName(result.end_reason))}}},
          {"geometry", SceneGeometry(*robot)},
          {"frames", SceneFrames(*robot, trajectory)},
          {"trace", SceneTrace(*robot, trajectory)}};
}

// the `sigel render` video of the episode (render/video_renderer.h), drawn into a scratch file
ApiResponse Video(const ServedExperiment& x, int run, std::uint64_t id, const ApiRequest& r) {
  const evo::Individual ind = FindIndividual(x, run, id);
  const config::Experiment e = x.Read([](const experiment::OutputFolder& f) { return f.experiment(); });
  sim::SimulationDef simulation = e.simulation;
  simulation.duration =
      QueryNumber(r, "duration", std::min(e.simulation.duration, kDefaultVideoSeconds), 0.0, kMaxVideoSeconds);
  std::shared_ptr<const sim::Robot> robot;
  try {
    robot = x.Robot();
  } catch (const InputError& error) {
    throw ApiError(400, fmt::format("cannot load the experiment's robot: {}", error.what()), "robot.model");
  }
  ApiResponse response;
  try {
    response.body = render::RenderMp4(*robot, vm::Decode(ind.program, e.controller), simulation, e.fitness);
  } catch (const render::RenderError& error) {
    throw ApiError(503, fmt::format("cannot render the video here: {}", error.what()));
  }
  response.content_type = "video/mp4";
  response.headers["Content-Disposition"] = fmt::format("attachment; filename=\"{}-run-{}-{}.mp4\"", x.id(), run, id);
  return response;
}

// --- steering -----------------------------------------------------------------------

json Schema() {
  std::map<std::string, std::string> defaults;
  for (const auto& [k, v] : config::ExperimentDefaults()) defaults[k] = v;
  json sections = json::array();
  std::string current = "\x01";
  for (const config::KeyDoc& k : config::ExperimentKeys()) {
    if (k.section != current) {
      current = std::string(k.section);
      sections.push_back({{"name", current}, {"keys", json::array()}});
    }
    const std::string full = k.section.empty() ? std::string(k.key) : fmt::format("{}.{}", k.section, k.key);
    json value;
    if (k.type == config::KeyType::kWeights || k.type == config::KeyType::kDurations) {
      value = json::object();
      for (const auto& [name, number] : defaults) {
        if (name.rfind(full + ".", 0) != 0) continue;
        value[name.substr(full.size() + 1)] =
            k.type == config::KeyType::kWeights ? json(std::stoi(number)) : json(std::stod(number));
      }
    } else {
      const std::string text = defaults.count(full) != 0 ? defaults.at(full) : "";
      switch (k.type) {
        case config::KeyType::kInteger:
          value = std::stoll(text);
          break;
        case config::KeyType::kNumber:
          value = std::stod(text);
          break;
        case config::KeyType::kBoolean:
          value = text == "true";
          break;
        case config::KeyType::kStringList:
          value = json::parse(text);
          break;
        default:
          value = text;
      }
    }
    json choices = json::array();
    std::string words(k.choices);
    std::replace(words.begin(), words.end(), ' ', '/');
    for (const std::string& c : Split(words)) choices.push_back(c);
    sections.back()["keys"].push_back({{"key", std::string(k.key)},
                                       {"type", std::string(config::KeyTypeName(k.type))},
                                       {"default", value},
                                       {"unit", std::string(k.unit)},
                                       {"doc", std::string(k.doc)},
                                       {"choices", choices}});
  }
  json fitness = json::array();
  for (std::string_view name : sim::kFitnessFunctions.names) fitness.push_back(std::string(name));
  json instructions = json::array();
  for (vm::Opcode op : vm::kAllOpcodes) instructions.push_back(std::string(vm::Mnemonic(op)));
  return {{"sections", sections},
          {"robots", sim::BuiltinRobotNames()},
          {"fitness", fitness},
          {"instructions", instructions}};
}

// the experiment text of a request: `toml` as given, or `values` written by the key table
std::string ExperimentSource(const json& body) {
  if (body.contains("values")) {
    if (body.contains("toml")) throw ApiError(400, "give \"toml\" or \"values\", not both", "values");
    return ExperimentText(body.at("values"));
  }
  if (!body.contains("toml")) {
    throw ApiError(400, "missing \"toml\" (the experiment file's text) or \"values\" (its keys' values)", "toml");
  }
  return StringField(body, "toml", true);
}

// the text that `values` make, unchecked beyond their types: what a form shows it will write
json Format(const ApiRequest& r) {
  const json body = ParseBody(r, false);
  if (!body.contains("values")) throw ApiError(400, "missing \"values\"", "values");
  return {{"toml", ExperimentText(body.at("values"))}};
}

json Check(const Catalog& catalog, const ApiRequest& r, std::chrono::milliseconds model_check_time) {
  const json body = ParseBody(r, false);
  const std::string text = ExperimentSource(body);
  const config::Experiment e = ParseChecked(text);
  try {
    catalog.CheckReads(e);
  } catch (const ApiError& error) {
    throw ApiError(error.status(), error.what(), error.field(), config::KeyLine(text, error.field()));
  }
  experiment::RobotCheck robot;
  try {
    robot = BoundedRobotCheck(e, model_check_time);
  } catch (const ApiError& error) {
    throw ApiError(error.status(), error.what(), error.field(), config::KeyLine(text, "robot.model"));
  } catch (const InputError& error) {
    throw ApiError(400, error.what(), "robot.model", config::KeyLine(text, "robot.model"));
  }
  try {
    const experiment::ExperimentCheck c = experiment::Check(e, robot);
    return {{"ok", true},
            {"summary", fmt::format("{}; start: {}", c.Summary(), c.robot.start)},
            {"robot",
             {{"name", c.robot.name},
              {"actuators", c.robot.actuators},
              {"sensor_channels", c.robot.channels},
              {"start", c.robot.start},
              {"settle_warning", c.robot.settle_warning}}},
            {"imports", c.imports}};
  } catch (const InputError& error) {
    throw ApiError(400, error.what(), "init.import", config::KeyLine(text, "init.import"));
  }
}

json CheckProgram(const Catalog& catalog, const ApiRequest& r) {
  const json body = ParseBody(r, false);
  const std::string text = StringField(body, "text", true);
  const std::string id = StringField(body, "experiment", false);
  vm::ControllerDef controller;
  if (!id.empty()) {
    const auto x = catalog.Find(id);
    if (!x) throw ApiError(404, fmt::format("no experiment \"{}\"", id), "experiment");
    controller = x->Read([](const experiment::OutputFolder& f) { return f.experiment().controller; });
  } else if (const std::string compat = StringField(body, "compat", false); !compat.empty()) {
    // the profile of the experiment being written, which reads SIGEL's text leniently
    const auto parsed = vm::ParseCompat(compat);
    if (!parsed) {
      throw ApiError(400, fmt::format("compat \"{}\": {}", compat, vm::kCompats.Join(", ", " or ")), "compat");
    }
    controller.compat = *parsed;
  }
  const std::vector<vm::Program> programs = CheckedPrograms(text, controller, !id.empty(), "text");
  std::size_t length = 0, effective = 0;
  for (const vm::Program& p : programs) {
    length += p.size();
    effective += vm::AnalyseEffectiveCode(p, controller).count;
  }
  return {{"ok", true}, {"programs", programs.size()}, {"length", length}, {"effective_length", effective}};
}

// a whole number as a JSON integer or a string of decimal digits (a 64-bit value past 2^53 does
// not survive JavaScript's numbers): its decimal text, for the path's own parsers
std::optional<std::string> WholeNumberText(const json& v) {
  if (v.is_number_unsigned()) return std::to_string(v.get<std::uint64_t>());
  if (v.is_number_integer()) return std::to_string(v.get<std::int64_t>());
  if (!v.is_string()) return std::nullopt;
  const std::string& s = v.get_ref<const std::string&>();
  if (s.empty() || s.find_first_not_of("0123456789") != std::string::npos) return std::nullopt;
  return s;
}

ApiResponse CreateExperiment(Catalog& catalog, const ApiRequest& r) {
  const json body = ParseBody(r, false);
  const std::string name = StringField(body, "name", true);
  const std::string text = ExperimentSource(body);
  const config::Experiment e = ParseChecked(text);
  std::vector<vm::Program> seeds;
  if (body.contains("seed")) {
    if (!body.at("seed").is_array()) throw ApiError(400, "\"seed\" must be an array", "seed");
    std::size_t i = 0;
    for (const json& s : body.at("seed")) {
      const std::string field = fmt::format("seed[{}]", i++);
      if (!s.is_object()) throw ApiError(400, fmt::format("{}: expected an object", field), field);
      if (s.contains("text")) {
        for (vm::Program& p : CheckedPrograms(StringField(s, "text", true), e.controller, true, field)) {
          seeds.push_back(std::move(p));
        }
        continue;
      }
      const std::string from = StringField(s, "experiment", true);
      const auto x = catalog.Find(from);
      if (!x) throw ApiError(404, fmt::format("{}: no experiment \"{}\"", field, from), field);
      const auto run_text = s.contains("run") ? WholeNumberText(s.at("run")) : std::nullopt;
      const auto id_text = s.contains("individual") ? WholeNumberText(s.at("individual")) : std::nullopt;
      if (!run_text || !id_text) {
        throw ApiError(
            400, fmt::format("{}: needs \"run\" and \"individual\", each an integer or a string of digits", field),
            field);
      }
      const int run = RunIndex(*x, *run_text);
      const evo::Individual ind = FindIndividual(*x, run, IndividualId(*id_text));
      try {
        vm::Decode(ind.program, e.controller);
      } catch (const InputError& error) {
        throw ApiError(400, fmt::format("{}: {}", field, error.what()), field);
      }
      seeds.push_back(ind.program);
    }
  }
  const std::string id = catalog.Create(name, text, seeds);
  return Json({{"id", id}}, 201);
}

}  // namespace

// --- routing -----------------------------------------------------------------------

Api::Api(Catalog& catalog, std::chrono::milliseconds model_check_time)
    : catalog_(catalog), model_check_time_(model_check_time) {}

ApiResponse Api::Handle(const ApiRequest& request) const {
  try {
    return Route(request);
  } catch (const MethodError& e) {
    ApiResponse r{e.status(), "application/json", ErrorBody(e.what()), {}};
    r.headers["Allow"] = e.allow();
    return r;
  } catch (const ApiError& e) {
    return {e.status(), "application/json", ErrorBody(e.what(), e.field(), e.line()), {}};
  } catch (const InputError& e) {
    // a store that cannot be read, an unknown generation: the request named something missing
    return {404, "application/json", ErrorBody(e.what()), {}};
  } catch (const std::exception& e) {
    return {500, "application/json", ErrorBody(fmt::format("internal error: {}", e.what())), {}};
  }
}

ApiResponse Api::Route(const ApiRequest& r) const {
  const std::vector<std::string> s = Split(r.path);
  if (s.empty() || s[0] != "api") throw ApiError(404, fmt::format("no such API path: {}", r.path));
  const std::size_t n = s.size();
  if (n == 2 && s[1] == "schema") {
    RequireMethod(r, "GET");
    return Json(Schema());
  }
  if (n == 2 && s[1] == "check") {
    RequireMethod(r, "POST");
    return Json(Check(catalog_, r, model_check_time_));
  }
  if (n == 2 && s[1] == "format") {
    RequireMethod(r, "POST");
    return Json(Format(r));
  }
  if (n == 3 && s[1] == "programs" && s[2] == "check") {
    RequireMethod(r, "POST");
    return Json(CheckProgram(catalog_, r));
  }
  if (n >= 2 && s[1] == "experiments") {
    if (n == 2) {
      if (r.method == "POST") return CreateExperiment(catalog_, r);
      if (r.method != "GET") throw MethodError(fmt::format("{} {}: use GET or POST", r.method, r.path), "GET, POST");
      json list = json::array();
      for (const auto& x : catalog_.All()) {
        try {
          list.push_back(Summary(*x, View(*x, false)));
        } catch (const InputError&) {
          // a folder that cannot be read right now is left out of the list
        }
      }
      return Json(list);
    }
    const std::shared_ptr<ServedExperiment> x = catalog_.Find(s[2]);
    if (!x) throw ApiError(404, fmt::format("no experiment \"{}\"", s[2]));
    if (n == 3) {
      RequireMethod(r, "GET");
      return Json(Detail(*x));
    }
    if (n == 4 && s[3] == "stats") {
      RequireMethod(r, "GET");
      return Json(Stats(*x));
    }
    if (n == 4 && s[3] == "start") {
      RequireMethod(r, "POST");
      const json body = ParseBody(r, true);
      const int threads = static_cast<int>(IntegerField(body, "threads", 0, eval::kMaxThreads, "0: every core"));
      catalog_.Start(x->id(), threads);
      return Json({{"id", x->id()}, {"status", std::string(StatusName(Status::kRunning))}}, 202);
    }
    if (n == 4 && s[3] == "stop") {
      RequireMethod(r, "POST");
      catalog_.Stop(x->id());
      return Json({{"id", x->id()}, {"status", "stopping"}}, 202);
    }
    if (n >= 6 && s[3] == "runs") {
      const int run = RunIndex(*x, s[4]);
      if (n == 6 && s[5] == "population") {
        RequireMethod(r, "GET");
        return Json(Population(*x, run, r));
      }
      if (n >= 7 && s[5] == "individuals") {
        const std::uint64_t id = IndividualId(s[6]);
        if (n == 7) {
          RequireMethod(r, "GET");
          return Json(Individual(*x, run, id));
        }
        if (n == 8 && s[7] == "program") {
          RequireMethod(r, "GET");
          return ProgramFile(*x, run, id);
        }
        if (n == 8 && s[7] == "replay") {
          RequireMethod(r, "GET");
          return Json(Replay(*x, run, id, r));
        }
        if (n == 8 && s[7] == "video.mp4") {
          RequireMethod(r, "GET");
          return Video(*x, run, id, r);
        }
      }
    }
  }
  throw ApiError(404, fmt::format("no such API path: {}", r.path));
}

}  // namespace sigel::server
