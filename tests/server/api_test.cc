// The API handlers on real small stores, without sockets: every endpoint of
// docs/dashboard-api.md answers as the contract says, and every error case gives its 4xx.
#include "sigel/server/api.h"

#include <chrono>
#include <cmath>
#include <cstdint>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "sigel/common/error.h"
#include "sigel/config/experiment.h"
#include "sigel/config/experiment_keys.h"
#include "sigel/eval/thread_evaluator.h"
#include "sigel/sim/robot.h"
#include "sigel/store/store.h"
#include "sigel/vm/program_text.h"
#include "tests/config/key_limits.h"
#include "tests/server/server_fixture.h"

namespace sigel::server {
namespace {

namespace fs = std::filesystem;

using nlohmann::json;
using testing::kTinyExperiment;

class ApiTest : public testing::ServerTest {
 protected:
  ApiTest() { MakeFolder("tiny"); }

  // the API over served/ (and experiments/ when `creating`)
  Api& Open(bool creating = true) {
    catalog_ = std::make_unique<Catalog>(
        CatalogOptions{.dirs = {(dir_ / "served").string()},
                       .experiments = creating ? (dir_ / "experiments").string() : ""},
        hub_);
    api_ = std::make_unique<Api>(*catalog_);
    return *api_;
  }
  ApiResponse Get(const std::string& path, std::map<std::string, std::string> query = {}) {
    return api_->Handle({"GET", path, std::move(query), ""});
  }
  ApiResponse Post(const std::string& path, const std::string& body) { return api_->Handle({"POST", path, {}, body}); }
  static json Body(const ApiResponse& r) { return json::parse(r.body); }
  // waits until the experiment is no longer running here
  void WaitIdle(const std::string& id) {
    for (int i = 0; i < 6000 && catalog_->Find(id)->running_here(); ++i) {
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    ASSERT_FALSE(catalog_->Find(id)->running_here());
  }

  EventHub hub_;
  std::unique_ptr<Catalog> catalog_;
  std::unique_ptr<Api> api_;
};

TEST_F(ApiTest, ListsTheServedExperiments) {
  Open();
  const ApiResponse r = Get("/api/experiments");
  ASSERT_EQ(r.status, 200) << r.body;
  const json list = Body(r);
  ASSERT_EQ(list.size(), 1U);
  const json& x = list[0];
  EXPECT_EQ(x["id"], "tiny");
  EXPECT_EQ(x["name"], "tiny");
  EXPECT_EQ(x["robot"], "hopper");
  EXPECT_EQ(x["status"], "finished");
  EXPECT_EQ(x["runs"], 2);
  EXPECT_EQ(x["generations"], 4);
  EXPECT_EQ(x["generation"], 4);
  EXPECT_TRUE(x["best"].is_number());
  EXPECT_TRUE(x["eta_s"].is_null());
  EXPECT_EQ(x["writable"], false);
}

TEST_F(ApiTest, DetailHasTheStoredRunsAndTheExperimentText) {
  Open();
  const json x = Body(Get("/api/experiments/tiny"));
  const store::Store store = store::Store::Open((dir_ / "served" / "tiny").string(), false);
  const std::vector<store::RunRecord> runs = store.Runs();
  ASSERT_EQ(x["runs"].size(), runs.size());
  bool past_doubles = false;
  for (std::size_t i = 0; i < runs.size(); ++i) {
    // a seed is a string of its digits: past 2^53 a JSON number loses digits in JavaScript
    EXPECT_EQ(x["runs"][i]["seed"], std::to_string(runs[i].seed));
    past_doubles = past_doubles || runs[i].seed > (std::uint64_t{1} << 53);
    EXPECT_EQ(x["runs"][i]["digest"], runs[i].digest);
    EXPECT_EQ(x["runs"][i]["status"], "finished");
    EXPECT_EQ(x["runs"][i]["evaluations"], runs[i].evaluations);
    EXPECT_EQ(x["runs"][i]["best"].get<double>(), runs[i].best_fitness);
  }
  EXPECT_TRUE(past_doubles) << "the run seeds of seed 3 are past 2^53, the case the string is for";
  EXPECT_EQ(x["source"], kTinyExperiment);
  EXPECT_NE(x["resolved"].get<std::string>().find("population = 8"), std::string::npos);
}

TEST_F(ApiTest, StatsGiveMeanAndStandardErrorOverTheRuns) {
  Open();
  const json s = Body(Get("/api/experiments/tiny/stats"));
  const store::Store store = store::Store::Open((dir_ / "served" / "tiny").string(), false);
  const auto a = store.Stats(0);
  const auto b = store.Stats(1);
  ASSERT_EQ(s["runs"].size(), 2U);
  ASSERT_EQ(s["runs"][0]["points"].size(), a.size());
  ASSERT_EQ(s["summary"].size(), a.size());
  for (std::size_t g = 0; g < a.size(); ++g) {
    const json& row = s["summary"][g];
    EXPECT_EQ(row["generation"], a[g].generation);
    EXPECT_EQ(row["n"], 2);
    const double mean = (a[g].best + b[g].best) / 2.0;
    // two values: sample sd = |a - b| / sqrt 2, se = sd / sqrt 2 = |a - b| / 2
    EXPECT_DOUBLE_EQ(row["best_mean"].get<double>(), mean);
    EXPECT_NEAR(row["best_se"].get<double>(), std::abs(a[g].best - b[g].best) / 2.0, 1e-15);
    EXPECT_DOUBLE_EQ(row["mean_mean"].get<double>(), (a[g].mean + b[g].mean) / 2.0);
  }
}

TEST_F(ApiTest, PopulationAtAnyStoredGenerationSorted) {
  Open();
  const json latest = Body(Get("/api/experiments/tiny/runs/1/population"));
  EXPECT_EQ(latest["generation"], 4);
  EXPECT_EQ(latest["generations"], json::array({0, 1, 2, 3, 4}));
  ASSERT_EQ(latest["individuals"].size(), 8U);
  for (std::size_t i = 0; i < 8; ++i) EXPECT_EQ(latest["individuals"][i]["slot"], i);

  const json first = Body(Get("/api/experiments/tiny/runs/1/population", {{"generation", "0"}}));
  for (const json& ind : first["individuals"]) {
    EXPECT_EQ(ind["origin"], "random");
    EXPECT_EQ(ind["age"], 0);
    EXPECT_TRUE(ind["parents"].empty());
    EXPECT_LE(ind["effective_length"].get<int>(), ind["length"].get<int>());
  }
  const json sorted = Body(Get("/api/experiments/tiny/runs/1/population", {{"sort", "fitness"}, {"order", "desc"}}));
  for (std::size_t i = 1; i < 8; ++i) {
    EXPECT_GE(sorted["individuals"][i - 1]["fitness"].get<double>(), sorted["individuals"][i]["fitness"].get<double>());
  }
  const json by_length = Body(Get("/api/experiments/tiny/runs/1/population", {{"sort", "length"}}));
  for (std::size_t i = 1; i < 8; ++i) {
    EXPECT_LE(by_length["individuals"][i - 1]["length"].get<int>(), by_length["individuals"][i]["length"].get<int>());
  }
  EXPECT_EQ(Get("/api/experiments/tiny/runs/1/population", {{"sort", "colour"}}).status, 400);
  EXPECT_EQ(Get("/api/experiments/tiny/runs/1/population", {{"order", "up"}}).status, 400);
  EXPECT_EQ(Get("/api/experiments/tiny/runs/1/population", {{"generation", "9"}}).status, 404);
  EXPECT_EQ(Get("/api/experiments/tiny/runs/1/population", {{"generation", "x"}}).status, 400);
  EXPECT_EQ(Get("/api/experiments/tiny/runs/2/population").status, 404);
  EXPECT_EQ(Get("/api/experiments/tiny/runs/-1/population").status, 404);
}

TEST_F(ApiTest, IndividualWithProgramLineageAndHistory) {
  Open();
  const json pop = Body(Get("/api/experiments/tiny/runs/0/population", {{"sort", "fitness"}, {"order", "desc"}}));
  // the youngest of the best has ancestors
  std::uint64_t id = 0;
  for (const json& ind : pop["individuals"]) {
    if (!ind["parents"].empty()) {
      id = ind["id"];
      break;
    }
  }
  ASSERT_NE(id, 0U);
  const ApiResponse r = Get("/api/experiments/tiny/runs/0/individuals/" + std::to_string(id));
  ASSERT_EQ(r.status, 200) << r.body;
  const json ind = Body(r);
  EXPECT_EQ(ind["id"], id);
  EXPECT_EQ(ind["program"].size(), ind["length"]);
  int effective = 0;
  for (const json& line : ind["program"]) effective += line["effective"].get<bool>() ? 1 : 0;
  EXPECT_EQ(effective, ind["effective_length"]);
  EXPECT_EQ(ind["history"].size(), 5U);
  // every ancestor once, and every line of descent ends in generation 0
  std::set<std::uint64_t> ids;
  for (const json& a : ind["lineage"]) EXPECT_TRUE(ids.insert(a["id"].get<std::uint64_t>()).second);
  for (const json& p : ind["parents"]) EXPECT_EQ(ids.count(p.get<std::uint64_t>()), 1U);
  for (const json& a : ind["lineage"]) {
    if (a["parents"].empty()) {
      EXPECT_EQ(a["generation"], 0);
    }
    for (const json& p : a["parents"]) EXPECT_EQ(ids.count(p.get<std::uint64_t>()), 1U);
  }

  const ApiResponse file = Get("/api/experiments/tiny/runs/0/individuals/" + std::to_string(id) + "/program");
  ASSERT_EQ(file.status, 200);
  EXPECT_EQ(file.content_type.rfind("text/plain", 0), 0U);
  EXPECT_EQ(file.headers.at("Content-Disposition"),
            "attachment; filename=\"tiny-run-0-" + std::to_string(id) + ".txt\"");
  const vm::Program program = vm::ParseProgram(file.body);
  ASSERT_EQ(program.size(), ind["length"].get<std::size_t>());
  for (std::size_t i = 0; i < program.size(); ++i) {
    EXPECT_EQ(vm::FormatInstruction(program.code[i]), ind["program"][i]["text"]);
  }
  EXPECT_EQ(Get("/api/experiments/tiny/runs/0/individuals/999999").status, 404);
  EXPECT_EQ(Get("/api/experiments/tiny/runs/0/individuals/abc").status, 404);
}

TEST_F(ApiTest, ReplayRunsTheRealEpisode) {
  Open();
  const ApiResponse r = Get("/api/experiments/tiny/runs/0/individuals/1/replay", {{"duration", "0.5"}, {"fps", "20"}});
  ASSERT_EQ(r.status, 200) << r.body;
  const json j = Body(r);
  EXPECT_EQ(j["robot"], "hopper");
  EXPECT_DOUBLE_EQ(j["timestep"].get<double>(), 0.002);
  const std::size_t bodies = j["geometry"]["bodies"].size();
  ASSERT_GE(bodies, 2U);
  EXPECT_GE(j["torso"].get<int>(), 0);
  EXPECT_LT(j["torso"].get<std::size_t>(), bodies);
  EXPECT_EQ(j["geometry"]["bodies"][0]["parent"], -1);
  ASSERT_FALSE(j["geometry"]["geoms"].empty());
  bool plane = false;
  for (const json& g : j["geometry"]["geoms"]) {
    plane = plane || g["type"] == "plane";
    EXPECT_EQ(g["size"].size(), 3U);
    EXPECT_EQ(g["quat"].size(), 4U);
    EXPECT_EQ(g["rgba"].size(), 4U);
    EXPECT_LT(g["body"].get<int>(), static_cast<int>(bodies));
  }
  EXPECT_TRUE(plane);  // the floor hangs from the world
  // 0.5 s at 20 fps: frames at 0, 0.05, ... 0.5
  const json& frames = j["frames"];
  EXPECT_EQ(frames["t"].size(), 11U);
  ASSERT_EQ(frames["pos"].size(), frames["t"].size());
  EXPECT_EQ(frames["pos"][0].size(), bodies);
  EXPECT_EQ(frames["quat"][3][0].size(), 4U);
  const json& trace = j["trace"];
  EXPECT_EQ(trace["t"], frames["t"]);
  EXPECT_EQ(trace["sensors"][0].size(), trace["sensor_names"].size());
  EXPECT_EQ(trace["controls"][0].size(), trace["actuator_names"].size());
  EXPECT_FALSE(trace["actuator_names"].empty());
  EXPECT_TRUE(j["result"]["fitness"].is_number());
  EXPECT_EQ(j["result"]["end_reason"].get<std::string>().empty(), false);

  // the same episode as the run's: the replay of the experiment's duration gives the stored fitness
  const json ind = Body(Get("/api/experiments/tiny/runs/0/individuals/1"));
  const json full = Body(Get("/api/experiments/tiny/runs/0/individuals/1/replay"));
  EXPECT_EQ(full["result"]["fitness"].get<double>(), ind["fitness"].get<double>());
  EXPECT_EQ(full["frames"]["t"].size(), 16U);  // 0.5 s at the default 30 fps

  EXPECT_EQ(Get("/api/experiments/tiny/runs/0/individuals/1/replay", {{"duration", "121"}}).status, 400);
  EXPECT_EQ(Get("/api/experiments/tiny/runs/0/individuals/1/replay", {{"fps", "61"}}).status, 400);
  EXPECT_EQ(Get("/api/experiments/tiny/runs/0/individuals/1/replay", {{"fps", "0"}}).status, 400);
  EXPECT_EQ(Get("/api/experiments/tiny/runs/0/individuals/1/replay", {{"duration", "nan"}}).status, 400);
  // the sigel render video of the same episode: an MP4 (its first box is "ftyp")
  const ApiResponse video = Get("/api/experiments/tiny/runs/0/individuals/1/video.mp4");
  ASSERT_EQ(video.status, 200) << video.body;
  EXPECT_EQ(video.content_type, "video/mp4");
  ASSERT_GT(video.body.size(), 1000U);
  EXPECT_EQ(video.body.substr(4, 4), "ftyp");
  EXPECT_NE(video.headers.at("Content-Disposition").find("tiny-run-0-1.mp4"), std::string::npos);
  EXPECT_EQ(Get("/api/experiments/tiny/runs/0/individuals/1/video.mp4", {{"duration", "61"}}).status, 400);
}

TEST_F(ApiTest, SchemaHasEveryKeyWithItsDefault) {
  Open();
  const json s = Body(Get("/api/schema"));
  std::size_t keys = 0;
  for (const json& section : s["sections"]) keys += section["keys"].size();
  EXPECT_EQ(keys, config::ExperimentKeys().size());
  const config::Experiment defaults;
  for (const json& section : s["sections"]) {
    for (const json& k : section["keys"]) {
      if (section["name"] == "evolution" && k["key"] == "population") {
        EXPECT_EQ(k["default"], defaults.evolution.population);
      }
      if (section["name"] == "simulation" && k["key"] == "duration") {
        EXPECT_EQ(k["default"], defaults.simulation.duration);
        EXPECT_EQ(k["unit"], "s");
      }
      if (section["name"] == "controller" && k["key"] == "instructions") {
        EXPECT_EQ(k["default"]["MOVE"], 1000);
      }
      if (section["name"] == "fitness" && k["key"] == "function") {
        EXPECT_EQ(k["choices"].size(), 5U);
      }
      EXPECT_FALSE(k["doc"].get<std::string>().empty());
    }
  }
  EXPECT_EQ(s["fitness"].size(), 5U);
  EXPECT_EQ(s["instructions"].size(), 15U);
  EXPECT_NE(std::find(s["robots"].begin(), s["robots"].end(), "quadruped"), s["robots"].end());
}

TEST_F(ApiTest, CheckValidatesAsSigelCheck) {
  Open();
  const ApiResponse ok = Post("/api/check", json{{"toml", kTinyExperiment}}.dump());
  ASSERT_EQ(ok.status, 200) << ok.body;
  EXPECT_EQ(Body(ok)["ok"], true);
  EXPECT_NE(Body(ok)["summary"].get<std::string>().find("hopper"), std::string::npos);
  // the robot as sigel check describes it (experiment::CheckRobot), typed
  const json checked = Body(ok)["robot"];
  const sim::Robot hopper = sim::Robot::Load(config::ParseExperiment(kTinyExperiment, "tiny.toml").robot);
  EXPECT_EQ(checked["name"], hopper.name());
  EXPECT_EQ(checked["actuators"].get<std::size_t>(), hopper.actuators().size());
  EXPECT_EQ(checked["sensor_channels"].get<std::size_t>(), hopper.channels().size());
  EXPECT_FALSE(checked["start"].get<std::string>().empty());
  EXPECT_NE(Body(ok)["summary"].get<std::string>().find("; start: " + checked["start"].get<std::string>()),
            std::string::npos);
  EXPECT_EQ(Body(ok)["imports"], 0);
  // the programs to import are read as sigel check reads them: one missing names init.import
  const auto with_import = [](const std::string& path) {
    return json{{"toml", fmt::format("{}[init]\nimport = \"{}\"\nimport_fraction = 0.5\n", kTinyExperiment, path)}}
        .dump();
  };
  const ApiResponse no_import = Post("/api/check", with_import((dir_ / "served" / "nope.txt").string()));
  EXPECT_EQ(no_import.status, 400) << no_import.body;
  EXPECT_EQ(Body(no_import)["field"], "init.import");
  const json imported = Body(Post("/api/check", with_import(Write("served/two.txt", "LOAD 0,127\nMOVE 1\n"))));
  EXPECT_EQ(imported["imports"], 1) << imported.dump();

  const json range = Body(Post("/api/check", json{{"toml", "name = \"x\"\n[evolution]\npopulation = 1\n"}}.dump()));
  EXPECT_EQ(range["field"], "evolution.population");
  EXPECT_EQ(range["line"], 3);
  const json unknown = Body(Post("/api/check", json{{"toml", "[robot]\nmodel = \"hopper\"\nlegs = 4\n"}}.dump()));
  EXPECT_EQ(unknown["field"], "robot.legs");
  EXPECT_EQ(unknown["line"], 3);
  // found by Validate, after parsing: the line is looked up
  const json cross =
      Body(Post("/api/check", json{{"toml", "[evolution]\n\nmin_length = 50\nmax_length = 10\n"}}.dump()));
  EXPECT_EQ(cross["field"], "evolution.min_length");
  EXPECT_EQ(cross["line"], 3);
  const json syntax = Body(Post("/api/check", json{{"toml", "seed = 1\nruns = = 2\n"}}.dump()));
  EXPECT_EQ(syntax["line"], 2);
  const ApiResponse robot = Post("/api/check", json{{"toml", "[robot]\nmodel = \"no-such-robot\"\n"}}.dump());
  EXPECT_EQ(robot.status, 400);
  EXPECT_EQ(Body(robot)["field"], "robot.model");
  // a model outside the served folders is not read
  const ApiResponse outside = Post("/api/check", json{{"toml", "[robot]\nmodel = \"/etc/passwd.xml\"\n"}}.dump());
  EXPECT_EQ(outside.status, 403);
  EXPECT_EQ(Body(outside)["field"], "robot.model");
  EXPECT_EQ(Body(outside)["line"], 2);
  EXPECT_EQ(Post("/api/check", "{\"toml\": ").status, 400);
  EXPECT_EQ(Post("/api/check", "[1]").status, 400);
  EXPECT_EQ(Post("/api/check", "{}").status, 400);
  EXPECT_EQ(Post("/api/check", json{{"toml", 5}}.dump()).status, 400);
}

// kTinyExperiment as the values of its keys, as the dashboard's form sends them
json TinyValues() {
  return {{"name", "tiny"},
          {"seed", 3},
          {"runs", 2},
          {"robot.model", "hopper"},
          {"simulation.duration", 0.5},
          {"evolution.population", 8},
          {"evolution.generations", 4},
          {"evolution.min_length", 5},
          {"evolution.max_length", 30}};
}

TEST_F(ApiTest, FormatWritesTheKeysGivenInTheFilesOrder) {
  Open();
  const json values = {{"controller.instructions", {{"MOVE", 3}, {"ADD", "1"}}},
                       {"evolution.population", "16"},
                       {"seed", "9223372036854775807"},
                       {"name", "formed \"x\""},
                       {"robot.lock_joints", json::array({"a", "b"})},
                       {"robot.sense_contacts", true},
                       {"simulation.duration", 0.5},
                       {"controller.move_time", "0.25"},
                       {"controller.durations", {{"MOVE", "0.5"}}}};
  const ApiResponse r = Post("/api/format", json{{"values", values}}.dump());
  ASSERT_EQ(r.status, 200) << r.body;
  const std::string text = Body(r)["toml"];
  EXPECT_EQ(text,
            "name = \"formed \\\"x\\\"\"\nseed = 9223372036854775807\n\n[robot]\nlock_joints = [\"a\", \"b\"]\n"
            "sense_contacts = true\n\n[simulation]\nduration = 0.5\n\n[controller]\nmove_time = 0.25\n\n"
            "[controller.durations]\nMOVE = 0.5\n\n[controller.instructions]\nADD = 1\nMOVE = 3\n\n[evolution]\n"
            "population = 16\n");
  // the text reads back as the values
  const config::Experiment e = config::ParseExperiment(text, "formatted");
  EXPECT_EQ(e.name, "formed \"x\"");
  EXPECT_EQ(e.seed, 9223372036854775807ULL);
  EXPECT_EQ(e.evolution.population, 16);
  EXPECT_EQ(e.controller.move_time, 0.25);
  EXPECT_EQ(e.robot.lock_joints, (std::vector<std::string>{"a", "b"}));
  // a seed as a number or as a string of digits is the same seed
  EXPECT_EQ(Body(Post("/api/format", json{{"values", {{"seed", 5}}}}.dump()))["toml"], "seed = 5\n");
  EXPECT_EQ(Body(Post("/api/format", json{{"values", {{"seed", "5"}}}}.dump()))["toml"], "seed = 5\n");
  // only a table's own table given: no empty [controller] before it
  EXPECT_EQ(Body(Post("/api/format", json{{"values", {{"controller.instructions", json::object()}}}}.dump()))["toml"],
            "[controller.instructions]\n");
  EXPECT_EQ(Body(Post("/api/format", json{{"values", json::object()}}.dump()))["toml"], "");
}

// a value of the wrong JSON type is a 400 naming its key; so is a key the file does not have
TEST_F(ApiTest, FormatNamesTheKeyOfAValueOfTheWrongType) {
  Open();
  struct Case {
    json values;
    std::string field;
    std::string says;
  };
  const std::vector<Case> cases = {
      {{{"evolution.population", 1.5}}, "evolution.population", "expected an integer"},
      {{{"evolution.population", "12a"}}, "evolution.population", "expected an integer"},
      {{{"evolution.population", "+12"}}, "evolution.population", "expected an integer"},
      {{{"evolution.population", nullptr}}, "evolution.population", "expected an integer"},
      {{{"seed", "99999999999999999999"}}, "seed", "must be in 0..9223372036854775807"},
      {{{"seed", 18446744073709551615ULL}}, "seed", "must be in 0..9223372036854775807"},
      {{{"simulation.duration", "fast"}}, "simulation.duration", "expected a number"},
      {{{"simulation.duration", "nan"}}, "simulation.duration", "expected a number"},
      {{{"simulation.duration", "1e999"}}, "simulation.duration", "expected a number"},
      {{{"simulation.duration", ""}}, "simulation.duration", "expected a number"},
      {{{"robot.sense_contacts", "true"}}, "robot.sense_contacts", "expected true or false"},
      {{{"robot.lock_joints", "a, b"}}, "robot.lock_joints", "expected an array of strings"},
      {{{"robot.lock_joints", json::array({1})}}, "robot.lock_joints", "expected an array of strings"},
      {{{"name", 5}}, "name", "expected a string"},
      {{{"controller.instructions", json::array({"MOVE"})}}, "controller.instructions", "expected an object"},
      {{{"controller.instructions", {{"MOVE", 0.5}}}}, "controller.instructions.MOVE", "expected an integer"},
      {{{"controller.durations", {{"MOVE", "soon"}}}}, "controller.durations.MOVE", "expected a number"},
      {{{"evolution.colour", 1}}, "evolution.colour", "unknown key"},
      {{{"evolution", {{"population", 8}}}}, "evolution", "unknown key"},
  };
  for (const Case& c : cases) {
    const ApiResponse r = Post("/api/format", json{{"values", c.values}}.dump());
    EXPECT_EQ(r.status, 400) << c.values.dump() << ": " << r.body;
    EXPECT_EQ(Body(r).value("field", ""), c.field) << c.values.dump() << ": " << r.body;
    EXPECT_NE(Body(r).value("error", "").find(c.says), std::string::npos) << c.values.dump() << ": " << r.body;
    // the check and the create refuse it alike, and create nothing
    EXPECT_EQ(Body(Post("/api/check", json{{"values", c.values}}.dump())).value("field", ""), c.field);
    EXPECT_EQ(Post("/api/experiments", json{{"name", "typed"}, {"values", c.values}}.dump()).status, 400);
  }
  EXPECT_FALSE(fs::exists(dir_ / "experiments" / "typed"));
  EXPECT_EQ(Body(Post("/api/format", json{{"values", json::array({1})}}.dump())).value("field", ""), "values");
  EXPECT_EQ(Post("/api/format", "{}").status, 400);
  EXPECT_EQ(Get("/api/format").status, 405);
}

// values are checked as the text they make: the same errors, naming the key and its line there
TEST_F(ApiTest, CheckOfValuesIsTheCheckOfTheirText) {
  Open();
  const ApiResponse ok = Post("/api/check", json{{"values", TinyValues()}}.dump());
  ASSERT_EQ(ok.status, 200) << ok.body;
  EXPECT_NE(Body(ok)["summary"].get<std::string>().find("hopper"), std::string::npos);

  const std::vector<json> invalid = {
      {{"name", "x"}, {"evolution.population", "1"}},
      {{"evolution.min_length", 50}, {"evolution.max_length", 10}},
      {{"runs", 0}},
      {{"name", "a/b"}},
      {{"seed", "-1"}},
      {{"controller.instructions", {{"FLY", 1}}}},
      {{"controller.instructions", {{"MOVE", "2000000"}}}},
      {{"controller.instructions", {{"a b = 1", 1}}}},
      {{"controller.durations", {{"MOVE", 0}}}},
      {{"fitness.function", "swimming"}},
      {{"robot.model", "no-such-robot"}},
      {{"robot.model", "/etc/passwd.xml"}},
  };
  for (const json& values : invalid) {
    const std::string text = Body(Post("/api/format", json{{"values", values}}.dump()))["toml"];
    const ApiResponse by_values = Post("/api/check", json{{"values", values}}.dump());
    const ApiResponse by_text = Post("/api/check", json{{"toml", text}}.dump());
    EXPECT_GE(by_values.status, 400) << values.dump() << ": " << by_values.body;
    EXPECT_EQ(by_values.status, by_text.status) << values.dump();
    EXPECT_EQ(by_values.body, by_text.body) << values.dump() << "\n" << text;
    EXPECT_FALSE(Body(by_values).value("field", "").empty()) << values.dump() << ": " << by_values.body;
  }
  const json range = Body(Post("/api/check", json{{"values", invalid[0]}}.dump()));
  EXPECT_EQ(range["field"], "evolution.population");
  EXPECT_EQ(range["line"], 4);  // name, a blank line, [evolution], population
  const json mnemonic = Body(Post("/api/check", json{{"values", invalid[5]}}.dump()));
  EXPECT_EQ(mnemonic["field"], "controller.instructions.FLY");
  // a name that is no bare TOML key is quoted: the parser names it, no syntax error
  EXPECT_EQ(Body(Post("/api/check", json{{"values", invalid[7]}}.dump()))["field"], "controller.instructions.a b = 1");

  const ApiResponse both = Post("/api/check", json{{"toml", kTinyExperiment}, {"values", TinyValues()}}.dump());
  EXPECT_EQ(both.status, 400);
  EXPECT_EQ(Body(both)["field"], "values");
  EXPECT_EQ(Body(Post("/api/check", "{}"))["field"], "toml");
}

TEST_F(ApiTest, CreatesFromValuesTheSameExperimentAsFromItsText) {
  Open();
  const ApiResponse created = Post("/api/experiments", json{{"name", "by-values"}, {"values", TinyValues()}}.dump());
  ASSERT_EQ(created.status, 201) << created.body;
  const json mine = Body(Get("/api/experiments/by-values"));
  EXPECT_EQ(mine["source"], Body(Post("/api/format", json{{"values", TinyValues()}}.dump()))["toml"]);
  EXPECT_EQ(mine["resolved"], Body(Get("/api/experiments/tiny"))["resolved"]);
  EXPECT_EQ(mine["writable"], true);

  // ids and runs of seeds may come as strings of digits, as 64-bit values must from JavaScript
  const json best = Body(Get("/api/experiments/tiny/runs/1/population", {{"sort", "fitness"}, {"order", "desc"}}));
  const std::string picked = std::to_string(best["individuals"][0]["id"].get<std::uint64_t>());
  const json seeded = {{"name", "seeded-by-values"},
                       {"values", TinyValues()},
                       {"seed", json::array({{{"experiment", "tiny"}, {"run", "1"}, {"individual", picked}}})}};
  ASSERT_EQ(Post("/api/experiments", seeded.dump()).status, 201);
  // one seed of 8 slots
  const std::string resolved = Body(Get("/api/experiments/seeded-by-values"))["resolved"];
  EXPECT_NE(resolved.find("import_fraction = 0.125"), std::string::npos) << resolved;

  json bad_range = TinyValues();
  bad_range["runs"] = "0";
  const ApiResponse invalid = Post("/api/experiments", json{{"name", "bad"}, {"values", bad_range}}.dump());
  EXPECT_EQ(invalid.status, 400);
  EXPECT_EQ(Body(invalid)["field"], "runs");
  EXPECT_EQ(Body(invalid)["line"], 3);
  EXPECT_FALSE(fs::exists(dir_ / "experiments" / "bad"));
  for (const json& individual : {json("abc"), json("-3"), json(""), json(1.5), json(nullptr)}) {
    const ApiResponse r =
        Post("/api/experiments",
             json{{"name", "bad-seed"},
                  {"values", TinyValues()},
                  {"seed", json::array({{{"experiment", "tiny"}, {"run", 1}, {"individual", individual}}})}}
                 .dump());
    EXPECT_EQ(r.status, 400) << individual.dump() << ": " << r.body;
    EXPECT_EQ(Body(r).value("field", ""), "seed[0]") << r.body;
  }
  EXPECT_FALSE(fs::exists(dir_ / "experiments" / "bad-seed"));
}

TEST_F(ApiTest, ProgramCheckNamesTheLine) {
  MakeFolder("no-jumps",
             "name = \"nj\"\n[robot]\nmodel = \"hopper\"\n[simulation]\nduration = 0.2\n"
             "[controller.instructions]\nADD = 1\nMOVE = 1\n[evolution]\npopulation = 4\ngenerations = 0\n"
             "min_length = 2\nmax_length = 4\ncrossover = 0\n",
             false);
  Open();
  const json ok = Body(Post("/api/programs/check", json{{"text", "ADD 1,2\n# comment\n\nMOVE 3\nADD 4,5\n"}}.dump()));
  EXPECT_EQ(ok["ok"], true);
  EXPECT_EQ(ok["length"], 3);
  EXPECT_LE(ok["effective_length"].get<int>(), 3);
  const ApiResponse bad = Post("/api/programs/check", json{{"text", "ADD 1,2\n\nFLY 3\n"}}.dump());
  EXPECT_EQ(bad.status, 400);
  EXPECT_EQ(Body(bad)["line"], 3);
  // allowed by the language, but not by this experiment's instructions
  const ApiResponse disallowed =
      Post("/api/programs/check", json{{"text", "ADD 1,2\n# x\nJMP 1\n"}, {"experiment", "no-jumps"}}.dump());
  EXPECT_EQ(disallowed.status, 400);
  EXPECT_EQ(Body(disallowed)["line"], 3);
  EXPECT_EQ(Post("/api/programs/check", json{{"text", "# nothing\n"}}.dump()).status, 400);
  EXPECT_EQ(Post("/api/programs/check", json{{"text", "ADD 1,2\n"}, {"experiment", "nope"}}.dump()).status, 404);
}

TEST_F(ApiTest, ProgramCheckReadsSigelsBlocksByTheProfile) {
  Open();
  // a pool file's two blocks; the second has a line without a mnemonic, which SIGEL skips
  const std::string pool =
      "NAME=1\nPROGRAM BEGIN{\n       ADD 1,2\n       MOVE 3\n}PROGRAM END;\nNAME=2\nPROGRAM BEGIN{\n"
      "       ---\n       SUB 28805,-11782\n}PROGRAM END;\n";
  const json sigel = Body(Post("/api/programs/check", json{{"text", pool}, {"compat", "sigel-1.3"}}.dump()));
  EXPECT_EQ(sigel["programs"], 2);
  EXPECT_EQ(sigel["length"], 3);
  const ApiResponse strict = Post("/api/programs/check", json{{"text", pool}}.dump());
  EXPECT_EQ(strict.status, 400);
  EXPECT_EQ(Body(strict)["line"], 8);
  EXPECT_EQ(Post("/api/programs/check", json{{"text", pool}, {"compat", "sigel-9"}}.dump()).status, 400);
}

TEST_F(ApiTest, CreatesOnlyInsideTheExperimentsFolder) {
  Open();
  const json body = {{"name", "mine"}, {"toml", kTinyExperiment}};
  const ApiResponse created = Post("/api/experiments", body.dump());
  ASSERT_EQ(created.status, 201) << created.body;
  EXPECT_EQ(Body(created)["id"], "mine");
  EXPECT_TRUE(fs::exists(dir_ / "experiments" / "mine" / "sigel.db"));
  const json mine = Body(Get("/api/experiments/mine"));
  EXPECT_EQ(mine["status"], "new");
  EXPECT_EQ(mine["writable"], true);
  EXPECT_EQ(mine["generation"], -1);
  const ApiResponse taken = Post("/api/experiments", body.dump());
  EXPECT_EQ(taken.status, 409);
  EXPECT_EQ(Body(taken).value("field", ""), "name");  // a form shows it at its name
  EXPECT_EQ(Post("/api/experiments", json{{"name", "tiny"}, {"toml", kTinyExperiment}}.dump()).status, 409);
  EXPECT_EQ(Post("/api/experiments", json{{"name", "../up"}, {"toml", kTinyExperiment}}.dump()).status, 400);
  EXPECT_EQ(Post("/api/experiments", json{{"name", ".."}, {"toml", kTinyExperiment}}.dump()).status, 400);
  EXPECT_FALSE(fs::exists(dir_ / "up"));
  const ApiResponse invalid = Post("/api/experiments", json{{"name", "bad"}, {"toml", "runs = 0\n"}}.dump());
  EXPECT_EQ(invalid.status, 400);
  EXPECT_EQ(Body(invalid)["field"], "runs");
  EXPECT_FALSE(fs::exists(dir_ / "experiments" / "bad"));
  // reading from outside the served folders is not allowed
  const ApiResponse outside =
      Post("/api/experiments",
           json{{"name", "steal"}, {"toml", "[init]\nimport = \"/etc\"\nimport_fraction = 0.5\n"}}.dump());
  EXPECT_EQ(outside.status, 403);
  // served folders of others are read-only
  EXPECT_EQ(Post("/api/experiments/tiny/start", "{}").status, 403);
  EXPECT_EQ(Post("/api/experiments/tiny/stop", "{}").status, 403);
}

TEST_F(ApiTest, NoCreatingWithoutAnExperimentsFolder) {
  Open(false);
  EXPECT_EQ(Post("/api/experiments", json{{"name", "mine"}, {"toml", kTinyExperiment}}.dump()).status, 403);
}

TEST_F(ApiTest, SeedsBecomeGenerationZero) {
  Open();
  const json best = Body(Get("/api/experiments/tiny/runs/1/population", {{"sort", "fitness"}, {"order", "desc"}}));
  const std::uint64_t picked = best["individuals"][0]["id"];
  const std::string text = "MOVE 1\nLOAD 0,100\nMOVE 2\n";
  const json body = {
      {"name", "seeded"},
      {"toml", kTinyExperiment},
      {"seed", json::array({{{"text", text}}, {{"experiment", "tiny"}, {"run", 1}, {"individual", picked}}})}};
  const ApiResponse created = Post("/api/experiments", body.dump());
  ASSERT_EQ(created.status, 201) << created.body;
  ASSERT_EQ(Post("/api/experiments/seeded/start", json{{"threads", 1}}.dump()).status, 202);
  WaitIdle("seeded");
  const json first = Body(Get("/api/experiments/seeded/runs/0/population", {{"generation", "0"}}));
  int imported = 0;
  for (const json& ind : first["individuals"]) imported += ind["origin"] == "imported" ? 1 : 0;
  EXPECT_EQ(imported, 2);
  const json slot0 = Body(Get("/api/experiments/seeded/runs/0/individuals/" +
                              std::to_string(first["individuals"][0]["id"].get<std::uint64_t>())));
  EXPECT_EQ(slot0["program"].size(), 3U);
  EXPECT_EQ(slot0["program"][1]["text"], "LOAD 0,100");

  // a broken seed names its place and line
  const ApiResponse broken =
      Post("/api/experiments",
           json{{"name", "broken"}, {"toml", kTinyExperiment}, {"seed", json::array({{{"text", "MOVE 1\nMOVE\n"}}})}}
               .dump());
  EXPECT_EQ(broken.status, 400);
  EXPECT_EQ(Body(broken)["field"], "seed[0]");
  EXPECT_EQ(Body(broken)["line"], 2);
  EXPECT_EQ(Post("/api/experiments",
                 json{{"name", "b2"},
                      {"toml", kTinyExperiment},
                      {"seed", json::array({{{"experiment", "tiny"}, {"run", 0}, {"individual", 99999}}})}}
                     .dump())
                .status,
            404);
}

TEST_F(ApiTest, StartStopAndResumeAWritableExperiment) {
  Open();
  ASSERT_EQ(Post("/api/experiments", json{{"name", "run-me"}, {"toml", kTinyExperiment}}.dump()).status, 201);
  EXPECT_EQ(Post("/api/experiments/run-me/stop", "").status, 409);  // not running
  EXPECT_EQ(Post("/api/experiments/run-me/start", json{{"threads", -1}}.dump()).status, 400);
  ASSERT_EQ(Post("/api/experiments/run-me/start", "").status, 202);
  WaitIdle("run-me");
  const json done = Body(Get("/api/experiments/run-me"));
  EXPECT_EQ(done["status"], "finished");
  const json served = Body(Get("/api/experiments/tiny"));
  // the same experiment gives the same digests, whoever runs it
  for (std::size_t r = 0; r < 2; ++r) EXPECT_EQ(done["runs"][r]["digest"], served["runs"][r]["digest"]);
  EXPECT_EQ(Post("/api/experiments/run-me/start", "").status, 409);  // finished
}

// {"threads": 100000} aborted the server in pthread_create, 2147483647 crashed it in TBB: the
// API takes the evaluator's own range, which the evaluator itself also enforces
TEST_F(ApiTest, StartTakesOnlyTheEvaluatorsThreadRange) {
  Open();
  ASSERT_EQ(Post("/api/experiments", json{{"name", "run-me"}, {"toml", kTinyExperiment}}.dump()).status, 201);
  for (const char* threads : {"100000", "2147483647", "4294967297", "18446744073709551615", "1025", "-1", "1e3",
                              "2.5", "\"4\"", "null"}) {
    const ApiResponse r = Post("/api/experiments/run-me/start", fmt::format("{{\"threads\": {}}}", threads));
    EXPECT_EQ(r.status, 400) << threads << ": " << r.body;
    EXPECT_EQ(Body(r).value("field", ""), "threads") << threads << ": " << r.body;
    EXPECT_FALSE(catalog_->Find("run-me")->running_here()) << threads;
  }
  EXPECT_NE(Body(Post("/api/experiments/run-me/start", "{\"threads\": 100000}")).value("error", "").find("1024"),
            std::string::npos);
  ASSERT_EQ(Post("/api/experiments/run-me/start", fmt::format("{{\"threads\": {}}}", 1)).status, 202);
  WaitIdle("run-me");
  EXPECT_THROW(eval::ThreadEvaluator(eval::EvalSetup{}, eval::kMaxThreads + 1), InputError);
  EXPECT_THROW(eval::ThreadEvaluator(eval::EvalSetup{}, 100000), InputError);
}

// "threads": 0 is the documented "every core", the lower end of the range: taken, as 1 is
TEST_F(ApiTest, StartTakesThreadsZeroForEveryCore) {
  Open();
  ASSERT_EQ(Post("/api/experiments", json{{"name", "every-core"}, {"toml", kTinyExperiment}}.dump()).status, 201);
  const ApiResponse r = Post("/api/experiments/every-core/start", json{{"threads", 0}}.dump());
  ASSERT_EQ(r.status, 202) << r.body;
  WaitIdle("every-core");
  EXPECT_EQ(Body(Get("/api/experiments/every-core"))["status"], "finished");
}

// a body may nest kMaxBodyNesting arrays and objects; one level more is refused before it is built
TEST_F(ApiTest, ABodyMayNestAsDeepAsTheLimitAndNoDeeper) {
  Open();
  // {"toml": "...", "x": [[...[0]...]]}: the object is level 1, each array one more
  const auto nested = [](std::size_t levels) {
    return fmt::format(R"({{"toml": {}, "x": {}0{}}})", json(kTinyExperiment).dump(), std::string(levels - 1, '['),
                       std::string(levels - 1, ']'));
  };
  const ApiResponse deepest = Post("/api/check", nested(std::size_t{kMaxBodyNesting}));
  EXPECT_EQ(deepest.status, 200) << deepest.body;
  const ApiResponse deeper = Post("/api/check", nested(std::size_t{kMaxBodyNesting} + 1));
  EXPECT_EQ(deeper.status, 400) << deeper.body;
  EXPECT_NE(Body(deeper).value("error", "").find("deeper than 64 levels"), std::string::npos) << deeper.body;
}

// found by the hostile pass: both were 500 (an exception the handlers did not expect); a 500
// only ever means a bug
TEST_F(ApiTest, AnOverflowingNumberOrATooLongNameIsABadRequest) {
  Open();
  for (const char* body : {R"({"toml": 1e999})", R"({"toml": -1e999})", R"({"name": "x", "toml": 1e400})"}) {
    const ApiResponse r = Post("/api/check", body);
    EXPECT_EQ(r.status, 400) << body << ": " << r.body;
    EXPECT_NE(Body(r).value("error", "").find("malformed JSON"), std::string::npos) << r.body;
  }
  EXPECT_EQ(Post("/api/experiments", R"({"name": "x", "toml": 1e999})").status, 400);
  EXPECT_EQ(Post("/api/experiments/tiny/start", R"({"threads": 1e999})").status, 400);
  const ApiResponse long_name =
      Post("/api/experiments", json{{"name", std::string(300, 'a')}, {"toml", kTinyExperiment}}.dump());
  EXPECT_EQ(long_name.status, 400) << long_name.body;
  EXPECT_EQ(Body(long_name).value("field", ""), "name");
  const ApiResponse huge_name =
      Post("/api/experiments", json{{"name", std::string(500000, 'a')}, {"toml", kTinyExperiment}}.dump());
  EXPECT_EQ(huge_name.status, 400) << huge_name.body.substr(0, 200);
  EXPECT_EQ(Post("/api/experiments", json{{"name", std::string(kMaxNameLength, 'a')}, {"toml", kTinyExperiment}}.dump())
                .status,
            201);
  EXPECT_EQ(Post("/api/experiments", json{{"name", ".."}, {"toml", kTinyExperiment}}.dump()).status, 400);
  EXPECT_EQ(Post("/api/experiments", json{{"name", "a/b"}, {"toml", kTinyExperiment}}.dump()).status, 400);
}

TEST_F(ApiTest, ErrorsAreJsonWithTheirStatus) {
  Open();
  const ApiResponse unknown = Get("/api/experiments/nope");
  EXPECT_EQ(unknown.status, 404);
  EXPECT_TRUE(Body(unknown).contains("error"));
  EXPECT_EQ(Get("/api/nothing").status, 404);
  EXPECT_EQ(Get("/api/experiments/tiny/runs/0/everything").status, 404);
  const ApiResponse method = api_->Handle({"DELETE", "/api/experiments/tiny", {}, ""});
  EXPECT_EQ(method.status, 405);
  EXPECT_EQ(method.headers.at("Allow"), "GET");
  EXPECT_EQ(Get("/api/check").status, 405);
  EXPECT_EQ(api_->Handle({"PUT", "/api/experiments", {}, ""}).status, 405);
  EXPECT_EQ(Post("/api/experiments/nope/start", "").status, 404);
  EXPECT_EQ(Post("/api/experiments", "not json").status, 400);
  // found by the fuzzer (tests/fuzz/api_fuzz.cc): a path that is not UTF-8 is echoed in the
  // error, which must still be JSON rather than an exception
  const ApiResponse deep = Post("/api/check", std::string(100000, '[') + std::string(100000, ']'));
  EXPECT_EQ(deep.status, 400);
  EXPECT_NE(Body(deep).value("error", "").find("deeper than 64 levels"), std::string::npos) << deep.body;
  const ApiResponse bytes = Get("/api/experiments/ti\x89y/runs/0");
  EXPECT_EQ(bytes.status, 404);
  EXPECT_TRUE(Body(bytes).contains("error"));
}

// every limit of the key table through the dashboard's check: the limit is a 200, one beyond a
// 400 naming the key and its line, as the file's parser does (tests/config/key_limits.h)
TEST_F(ApiTest, EveryLimitHoldsThroughTheCheck) {
  Open();
  // the check reads the programs to import, as sigel check does
  const std::string import = Write("served/programs.txt", "LOAD 0,127\nMOVE 1\n");
  int checked = 0;
  for (const config::KeyDoc& k : config::ExperimentKeys()) {
    for (const config::testing::LimitProbe& p : config::testing::LimitProbes(k)) {
      int line = 0;
      // on the hopper, as fast to load as any robot
      std::string text = config::testing::FileWith(k, p.value, line, import);
      if (k.section != "robot") text += "[robot]\nmodel = \"hopper\"\n";
      const ApiResponse r = Post("/api/check", json{{"toml", text}}.dump());
      if (p.accepted) {
        EXPECT_EQ(r.status, 200) << k.full() << " = " << p.value << ": " << r.body;
      } else {
        EXPECT_EQ(r.status, 400) << k.full() << " = " << p.value << ": " << r.body;
        EXPECT_EQ(Body(r).value("field", ""), config::testing::ErrorKey(k)) << r.body;
        EXPECT_EQ(Body(r).value("line", 0), line) << k.full() << ": " << r.body << "\n" << text;
      }
      ++checked;
    }
  }
  EXPECT_GT(checked, 80);
}

// a model check cannot be interrupted: past the server's bound the request is answered anyway
TEST_F(ApiTest, AModelCheckIsAnsweredWithinItsTimeBound) {
  catalog_ = std::make_unique<Catalog>(CatalogOptions{.dirs = {(dir_ / "served").string()}, .experiments = ""}, hub_);
  // settings no other test checks, so that no remembered summary answers at once
  const std::string toml = "[robot]\nmodel = \"quadruped\"\nsettle_time = 0.77\n";
  api_ = std::make_unique<Api>(*catalog_, std::chrono::milliseconds(0));
  const ApiResponse late = Post("/api/check", json{{"toml", toml}}.dump());
  EXPECT_EQ(late.status, 503) << late.body;
  EXPECT_EQ(Body(late)["field"], "robot.model");
  EXPECT_EQ(Body(late)["line"], 2);
  EXPECT_NE(Body(late).value("error", "").find("took longer than 0 s"), std::string::npos) << late.body;
  // the default bound leaves time for a real check
  api_ = std::make_unique<Api>(*catalog_);
  const ApiResponse ok = Post("/api/check", json{{"toml", toml}}.dump());
  EXPECT_EQ(ok.status, 200) << ok.body;
  EXPECT_NE(Body(ok).value("summary", "").find("quadruped"), std::string::npos) << ok.body;
}

// a served folder rewritten (as by sigel run --force) is read afresh; one removed is a 404 and
// leaves the list at the next poll, with a "gone" status event
TEST_F(ApiTest, AServedFolderReplacedIsReloadedAndOneRemovedIsGone) {
  Open(false);
  ASSERT_EQ(Body(Get("/api/experiments/tiny"))["runs"].size(), 2U);
  const auto events = hub_.Subscribe();
  fs::remove_all(dir_ / "served" / "tiny");
  std::string one_run = kTinyExperiment;
  one_run.replace(one_run.find("runs = 2"), 8, "runs = 1");
  MakeFolder("tiny", one_run.c_str());
  const ApiResponse replaced = Get("/api/experiments/tiny");
  ASSERT_EQ(replaced.status, 200) << replaced.body;
  EXPECT_EQ(Body(replaced)["runs"].size(), 1U);
  EXPECT_EQ(Body(Get("/api/experiments/tiny/stats"))["runs"].size(), 1U);

  fs::remove_all(dir_ / "served" / "tiny");
  const ApiResponse removed = Get("/api/experiments/tiny");
  EXPECT_EQ(removed.status, 404) << removed.body;
  EXPECT_NE(Body(removed).value("error", "").find("no database any more"), std::string::npos) << removed.body;
  catalog_->Poll();
  EXPECT_TRUE(Body(Get("/api/experiments")).empty());
  bool gone = false;
  while (auto e = events->Next(std::chrono::milliseconds(0))) {
    if (e->name == "status" && json::parse(e->data) == json{{"experiment", "tiny"}, {"status", "gone"}}) gone = true;
  }
  EXPECT_TRUE(gone);
}

}  // namespace
}  // namespace sigel::server
