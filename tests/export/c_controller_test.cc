// The exported C controller against the virtual machine: random and evolved programs on three
// robots at three register widths, each run in a sigel episode whose sensor trace is then fed
// to the compiled C (gcc -std=c99 -Wall -Wextra -Werror -pedantic); every MOVE (actuator, value,
// time) must match. Also: the C builds for a 32-bit ARM microcontroller (clang --target), and
// the file reads as documented.
#include "sigel/export/c_controller.h"

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <ostream>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "sigel/common/error.h"
#include "sigel/common/hash.h"
#include "sigel/common/rng.h"
#include "sigel/eval/serial_evaluator.h"
#include "sigel/evo/evolution.h"
#include "sigel/sim/episode.h"
#include "sigel/sim/robot.h"
#include "sigel/sim/trajectory.h"
#include "sigel/vm/decoded_program.h"
#include "sigel/vm/machine.h"
#include "sigel/vm/program_generator.h"
#include "sigel/vm/program_text.h"

namespace sigel::exporter {
namespace {

namespace fs = std::filesystem;

constexpr double kTimestep = sim::kDefaultTimestep;  // the robots are loaded at it
constexpr double kDuration = 0.4;  // s per episode: 200 control periods

struct Command {
  long step = 0;
  int actuator = 0;
  double value = 0.0;
  long long time = 0;
  bool operator==(const Command&) const = default;
};

struct Case {
  vm::Program program;
  std::vector<std::vector<std::int32_t>> sensors;  // per control period, the register values
  std::vector<Command> expected;
};

// a scratch folder, removed at the end
struct TempDir {
  fs::path path;
  TempDir() {
    std::string pattern = (fs::temp_directory_path() / "sigel-export-XXXXXX").string();
    path = ::mkdtemp(pattern.data());
  }
  ~TempDir() { fs::remove_all(path); }
};

int Shell(const std::string& command) { return std::system(command.c_str()); }

void WriteFile(const fs::path& path, const std::string& text) { std::ofstream(path) << text; }

// runs `program` in an episode on `robot`, and replays the VM on the sensor trace it recorded
Case Record(const sim::Robot& robot, const vm::ControllerDef& controller, const vm::Program& program) {
  Case c;
  c.program = program;
  sim::SimulationDef sim{.duration = kDuration};
  sim::FitnessDef fitness;
  fitness.function = sim::FitnessFunction::kDistance;  // no early stop: every period is compared
  sim::Trajectory trace(robot, 10.0, true);
  sim::Episode episode(robot);
  const vm::DecodedProgram decoded = vm::Decode(program, controller);
  episode.Run(robot, decoded, sim, fitness, &trace);
  const std::size_t channels = robot.channels().size();
  const int nu = static_cast<int>(robot.actuators().size());
  vm::Machine machine;
  machine.Reset(decoded);
  const vm::Ticks step = vm::SecondsToTicks(kTimestep);
  std::vector<vm::ActuatorCommand> commands(decoded.MaxCommandsPerRun(step));
  // row k + 1 of the trace holds what the VM read during period k (row 0 is after the reset)
  for (std::size_t k = 0; k + 1 < trace.traced_steps(); ++k) {
    const double* row = trace.sensors().data() + (k + 1) * channels;
    const std::span<const double> readings(row, channels);
    std::vector<std::int32_t> registers;
    for (double s : readings) registers.push_back(vm::SensorToRegister(s, controller.register_bits));
    c.sensors.push_back(registers);
    const std::size_t n = machine.Run(decoded, step, readings, nu, commands);
    for (std::size_t i = 0; i < n; ++i) {
      c.expected.push_back(
          {static_cast<long>(k), commands[i].actuator, commands[i].value, static_cast<long long>(commands[i].time)});
    }
  }
  return c;
}

// the identifiers an exported .c file keeps to itself (its static helpers, its macros): renamed
// per file (helpers) or undefined after it (macros), so that many files share one translation unit
struct FileLocalNames {
  std::vector<std::string> statics, macros;
};
FileLocalNames FileLocal(const std::string& source) {
  FileLocalNames names;
  std::istringstream lines(source);
  const auto identifier = [](const std::string& line, std::size_t from) {
    std::size_t end = from;
    while (end < line.size() && (std::isalnum(static_cast<unsigned char>(line[end])) != 0 || line[end] == '_')) ++end;
    return line.substr(from, end - from);
  };
  for (std::string line; std::getline(lines, line);) {
    if (line.starts_with("static ")) {
      const std::size_t paren = line.find('(');
      std::size_t start = paren;
      while (start > 0 && (std::isalnum(static_cast<unsigned char>(line[start - 1])) != 0 || line[start - 1] == '_'))
        --start;
      if (paren != std::string::npos) names.statics.push_back(line.substr(start, paren - start));
    } else if (line.starts_with("#define ")) {
      names.macros.push_back(identifier(line, 8));
    }
  }
  return names;
}

// exports every case as its own controller and compiles them all, with a driver that feeds each
// its sensor trace, as ONE translation unit (one gcc process instead of one per controller, most
// of this test's time before); the first file is also compiled on its own, as a user would, so
// that it still has to include what it needs. Returns the commands each controller issued.
std::vector<std::vector<Command>> RunExported(const std::vector<Case>& cases, const CExportDef& def,
                                              const std::string& extra_flags = "") {
  TempDir dir;
  std::string includes, sources, runs;
  for (std::size_t i = 0; i < cases.size(); ++i) {
    CExportDef d = def;
    d.name = fmt::format("c{}", i);
    const CController c = ExportC(cases[i].program, d);
    WriteFile(dir.path / c.header_name, c.header);
    WriteFile(dir.path / (d.name + ".c"), c.source);
    includes += fmt::format("#include \"c{}.h\"\n", i);
    const FileLocalNames local = FileLocal(c.source);
    for (const std::string& f : local.statics) sources += fmt::format("#define {0} {1}_{0}\n", f, d.name);
    sources += fmt::format("#include \"{}.c\"\n", d.name);
    for (const std::string& f : local.statics) sources += fmt::format("#undef {}\n", f);
    for (const std::string& m : local.macros) sources += fmt::format("#undef {}\n", m);
    runs += fmt::format("  RUN({0}, c{0}, C{0});\n", i);
  }
  WriteFile(
      dir.path / "driver.c",
      "#include <stdio.h>\n#include <stdlib.h>\n" + includes + sources +
          "static FILE *in;\nstatic int32_t sensors[64];\n"
          "static long read_long(void) { long v; if (fscanf(in, \"%ld\", &v) != 1) exit(3); return v; }\n"
          "#define RUN(i, name, NAME) { \\\n"
          "  name##_state s; name##_command c[NAME##_MAX_COMMANDS + 1]; long k, steps = read_long(); \\\n"
          "  int j, m, channels = (int)read_long(); name##_init(&s); \\\n"
          "  for (k = 0; k < steps; ++k) { \\\n"
          "    for (j = 0; j < channels; ++j) sensors[j] = (int32_t)read_long(); \\\n"
          "    m = name##_step(&s, sensors, c); \\\n"
          "    if (m > NAME##_MAX_COMMANDS) return 4; \\\n"
          "    for (j = 0; j < m; ++j) printf(\"%d %ld %ld %ld %lld\\n\", i, k, (long)c[j].actuator, \\\n"
          "                                  (long)c[j].value, (long long)c[j].time); } }\n"
          "int main(int argc, char **argv) {\n  if (argc != 2 || (in = fopen(argv[1], \"r\")) == NULL) return 2;\n" +
          runs + "  return 0;\n}\n");
  std::ostringstream input;
  for (const Case& c : cases) {
    input << c.sensors.size() << ' ' << (c.sensors.empty() ? 0 : c.sensors[0].size()) << '\n';
    for (const auto& row : c.sensors) {
      for (std::int32_t v : row) input << v << ' ';
      input << '\n';
    }
  }
  WriteFile(dir.path / "input.txt", input.str());
  const fs::path exe = dir.path / "driver";
  const std::string gcc = fmt::format("gcc -std=c99 -Wall -Wextra -Werror -pedantic -pipe {} -I{}", extra_flags,
                                      dir.path.string());
  const std::string alone = fmt::format("{} -c -o {} {} 2>{}", gcc, (dir.path / "c0.o").string(),
                                        (dir.path / "c0.c").string(), (dir.path / "gcc.txt").string());
  const std::string compile = fmt::format("{} -o {} {} 2>{}", gcc, exe.string(), (dir.path / "driver.c").string(),
                                          (dir.path / "gcc.txt").string());
  if (!cases.empty() && Shell(alone) != 0) {
    std::ifstream log(dir.path / "gcc.txt");
    ADD_FAILURE() << "an exported C file does not compile on its own: " << alone << "\n" << log.rdbuf();
    return {};
  }
  if (Shell(compile) != 0) {
    std::ifstream log(dir.path / "gcc.txt");
    ADD_FAILURE() << "the exported C does not compile: " << compile << "\n" << log.rdbuf();
    return {};
  }
  const fs::path out = dir.path / "out.txt";
  EXPECT_EQ(Shell(fmt::format("{} {} >{}", exe.string(), (dir.path / "input.txt").string(), out.string())), 0);
  std::vector<std::vector<Command>> issued(cases.size());
  std::ifstream result(out);
  std::size_t index = 0;
  Command c;
  long value = 0;
  while (result >> index >> c.step >> c.actuator >> value >> c.time) {
    c.value = vm::RegisterToCommand(static_cast<std::int32_t>(value), def.controller.register_bits);
    issued.at(index).push_back(c);
  }
  return issued;
}

vm::ControllerDef Controller(int registers, int bits) {
  vm::ControllerDef c;
  c.registers = registers;
  c.register_bits = bits;
  c.max_delay_ms = 40;  // DELAY's cap is reached within an episode
  c.move_time = 0.004;  // many commands per episode, and several MOVEs in one control period
  c.language = vm::Language::AllInstructions();
  return c;
}

// the best few programs of a short evolution on `robot`
std::vector<vm::Program> Evolved(const sim::Robot& robot, const vm::ControllerDef& controller) {
  eval::EvalSetup setup{
      .robot = &robot, .controller = controller, .simulation = {.duration = kDuration}, .fitness = {}};
  evo::EvolutionDef def;
  def.population = 12;
  def.min_length = 10;
  def.max_length = 60;
  const std::vector<vm::Program> seeds = {vm::LoadProgramFile(SIGEL_SOURCE_DIR "/experiments/programs/oscillator.txt")};
  evo::Evolution evolution(def, controller.language, evo::RunSeed(7, 0), seeds, 2);
  eval::SerialEvaluator evaluator(setup);
  evolution.EvaluatePopulation(evaluator);
  for (int g = 0; g < 3; ++g) evolution.RunGeneration(evaluator);
  std::vector<evo::Individual> population(evolution.population().begin(), evolution.population().end());
  std::sort(population.begin(), population.end(),
            [](const evo::Individual& a, const evo::Individual& b) { return a.fitness > b.fitness; });
  std::vector<vm::Program> best;
  for (std::size_t i = 0; i < 3; ++i) best.push_back(population[i].program);
  return best;
}

struct RobotCase {
  const char* robot;
  int registers;
  int bits;
  int random_programs;
};

void PrintTo(const RobotCase& c, std::ostream* os) { *os << c.robot; }

class ExportedController : public ::testing::TestWithParam<RobotCase> {};

TEST_P(ExportedController, IssuesTheVirtualMachinesCommandsOnItsSensorTrace) {
  const RobotCase& rc = GetParam();
  sim::RobotDef robot_def;
  robot_def.model = rc.robot;
  const sim::Robot robot = sim::Robot::Load(robot_def);
  const vm::ControllerDef controller = Controller(rc.registers, rc.bits);
  std::vector<vm::Program> programs = Evolved(robot, controller);
  programs.push_back(vm::LoadProgramFile(SIGEL_SOURCE_DIR "/experiments/programs/oscillator.txt"));
  for (const char* sigel13 : {"walker_1.txt", "insect_0.txt"}) {
    const fs::path path = fs::path(SIGEL_SOURCE_DIR) / "../shared/sigel13/programs" / sigel13;
    if (fs::exists(path)) programs.push_back(vm::LoadProgramFile(path.string()));
  }
  const std::size_t evolved_count = programs.size();
  Rng rng(Fnv1a64(std::string_view(rc.robot)));
  for (int i = 0; i < rc.random_programs; ++i) programs.push_back(vm::RandomProgram(controller.language, 1, 80, rng));

  std::vector<Case> cases;
  std::size_t commands = 0;
  for (const vm::Program& p : programs) {
    cases.push_back(Record(robot, controller, p));
    commands += cases.back().expected.size();
  }
  EXPECT_GT(commands, 10 * programs.size()) << "the programs should move the robot";
  // the evolved programs optimised as for a robot, the random ones quickly
  const auto split = cases.begin() + static_cast<std::ptrdiff_t>(evolved_count);
  const std::vector<Case> evolved(cases.begin(), split);
  const std::vector<Case> random(split, cases.end());
  const CExportDef def = DescribeRobot(robot, controller);
  for (const auto& [batch, flags] : {std::pair{&evolved, "-O2"}, std::pair{&random, "-O0"}}) {
    const std::vector<std::vector<Command>> issued = RunExported(*batch, def, flags);
    ASSERT_EQ(issued.size(), batch->size());
    int mismatches = 0;
    for (std::size_t i = 0; i < batch->size() && mismatches < 3; ++i) {
      if (issued[i] != (*batch)[i].expected) {
        ++mismatches;
        ADD_FAILURE() << rc.robot << " " << flags << " program " << i << ": " << issued[i].size()
                      << " commands from C, " << (*batch)[i].expected.size() << " from the VM\n"
                      << vm::FormatProgram((*batch)[i].program);
      }
    }
  }
}

// 1002 random programs in all, on three robots and three register widths
INSTANTIATE_TEST_SUITE_P(Robots, ExportedController,
                         ::testing::Values(RobotCase{"quadruped", 8, 8, 334}, RobotCase{"hexapod", 16, 16, 334},
                                           RobotCase{"biped", 4, 5, 334}),
                         [](const ::testing::TestParamInfo<RobotCase>& p) { return std::string(p.param.robot); });

TEST(ExportedControllerFile, BuildsForA32BitArmMicrocontroller) {
  if (Shell("command -v clang >/dev/null 2>&1") != 0) GTEST_SKIP() << "no clang: the ARM build is not checked";
  sim::RobotDef robot_def;
  robot_def.model = "quadruped";
  const sim::Robot robot = sim::Robot::Load(robot_def);
  const vm::ControllerDef controller = Controller(8, 8);
  Rng rng(12);
  CExportDef def = DescribeRobot(robot, controller);
  def.name = "walker";
  const CController c = ExportC(vm::RandomProgram(controller.language, 300, 300, rng), def);
  TempDir dir;
  WriteFile(dir.path / c.header_name, c.header);
  WriteFile(dir.path / "walker.c", c.source);
  const std::string object = (dir.path / "walker.o").string();
  ASSERT_EQ(Shell(fmt::format("clang --target=thumbv7em-none-eabi -mcpu=cortex-m4 -ffreestanding -std=c99 -Wall "
                              "-Wextra -Werror -pedantic -Os -c -o {} {}/walker.c",
                              object, dir.path.string())),
            0);
  // a 32-bit ARM object
  EXPECT_EQ(Shell(fmt::format("readelf -h {} | grep -q 'Machine: *ARM$'", object)), 0);
  EXPECT_EQ(Shell(fmt::format("readelf -h {} | grep -q 'Class: *ELF32$'", object)), 0);
}

TEST(ExportedControllerFile, NamesTheRobotsJointsAndTheProgramsOrigin) {
  sim::RobotDef robot_def;
  robot_def.model = "quadruped";
  const sim::Robot robot = sim::Robot::Load(robot_def);
  CExportDef def = DescribeRobot(robot, Controller(8, 8));
  def.name = "quad";
  def.provenance = {"experiment quickstart, run 0, generation 12, individual 345, fitness 0.25 */ not a comment end"};
  const CController c = ExportC(vm::ParseProgram("SENSE 1\nNOP\nADD 1,1\nMOVE 1\n"), def);
  EXPECT_EQ(c.header_name, "quad.h");
  EXPECT_NE(c.header.find("generation 12, individual 345, fitness 0.25 * / not"), std::string::npos);
  EXPECT_NE(c.header.find(fmt::format("/*    0: {}: joint position q", robot.channels()[0].name)), std::string::npos);
  EXPECT_NE(c.header.find(fmt::format("/*    0: {} (", robot.actuators()[0].name)), std::string::npos);
  EXPECT_NE(c.header.find("4 program lines, 3 effective"), std::string::npos) << c.header;
  EXPECT_NE(c.header.find("#define QUAD_STEP_TICKS INT64_C(2000000)"), std::string::npos);
  EXPECT_NE(c.source.find("#include \"quad.h\""), std::string::npos);
  // nothing but <stdint.h>, and no floating point in the step function
  EXPECT_EQ(c.header.find("#include <"), c.header.find("#include <stdint.h>"));
  EXPECT_EQ(c.source.find("#include <"), std::string::npos);
  const std::string step = c.source.substr(c.source.find("int quad_step("));
  EXPECT_EQ(step.find("double"), std::string::npos);
  EXPECT_EQ(step.find("float"), std::string::npos);
  EXPECT_EQ(step.find("malloc"), std::string::npos);
}

TEST(ExportedControllerFile, RefusesBadNamesAndDisallowedInstructions) {
  CExportDef def;
  def.timestep = kTimestep;
  def.name = "2walk";
  EXPECT_THROW(ExportC(vm::ParseProgram("NOP\n"), def), InputError);
  def.name = "walk-er";
  EXPECT_THROW(ExportC(vm::ParseProgram("NOP\n"), def), InputError);
  def.name = "walker";
  def.controller.language = vm::Language::AllInstructions();
  def.controller.language.SetWeight(vm::Opcode::kMul, 0);
  EXPECT_THROW(ExportC(vm::ParseProgram("MUL 1,2\n"), def), InputError);
}

// the C is sigel's own semantics: a program evolved under the sigel-1.3 profile (other drive and
// sensor numbers, scaling, jumps and timing) is refused rather than exported to behave otherwise
TEST(ExportedControllerFile, RefusesAControllerOfTheSigel13Profile) {
  CExportDef def;
  def.timestep = kTimestep;
  def.name = "walker";
  def.controller.compat = vm::Compat::kSigel13;
  try {
    ExportC(vm::ParseProgram("SENSE 1\nMOVE 1\n"), def);
    ADD_FAILURE() << "exported";
  } catch (const InputError& e) {
    EXPECT_NE(
        std::string(e.what()).find("controller.compat = \"sigel-1.3\": the C export writes sigel's own semantics"),
        std::string::npos)
        << e.what();
  }
  def.controller.compat = vm::Compat::kNone;
  EXPECT_NO_THROW(ExportC(vm::ParseProgram("SENSE 1\nMOVE 1\n"), def));
}

TEST(ExportedControllerFile, RefusesNamesWhoseHeaderShadowsAStandardOne) {
  // `--out stdint.c` wrote a stdint.h that the controller's own #include <stdint.h> then found
  for (const char* name : {"stdint", "math", "String", "stdbool", "time", "assert", "stdatomic"}) {
    try {
      CheckCName(name);
      ADD_FAILURE() << name << " passed";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("would shadow the standard C header"), std::string::npos) << e.what();
    }
  }
  for (const char* name : {"stdint2", "walker", "mathematics", "sigel_controller"}) {
    EXPECT_NO_THROW(CheckCName(name)) << name;
  }
}

}  // namespace
}  // namespace sigel::exporter
