// sigel vm: run, analyse and generate controller programs without any physics.
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <memory>
#include <numbers>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <CLI/CLI.hpp>

#include "apps/sigel/commands.h"
#include "apps/sigel/experiment_overrides.h"
#include "sigel/common/error.h"
#include "sigel/common/rng.h"
#include "sigel/common/text_file.h"
#include "sigel/sim/robot.h"
#include "sigel/vm/controller_def.h"
#include "sigel/vm/decoded_program.h"
#include "sigel/vm/effective_code.h"
#include "sigel/vm/machine.h"
#include "sigel/vm/program_binary.h"
#include "sigel/vm/program_generator.h"
#include "sigel/vm/program_text.h"

namespace sigel::app {

namespace {

// bounds on the work a command is asked for (an experiment's own bounds: docs/experiments.md)
constexpr double kMaxVmSteps = 5e7;
constexpr int kMaxChannels = 10'000;
constexpr std::size_t kMaxGeneratedLines = 100'000;

void AddCompatOption(CLI::App& cmd, vm::ControllerDef& def) {
  cmd.add_option_function<std::string>(
         "--compat",
         [&def](const std::string& name) { def.compat = vm::ParseCompat(name).value_or(vm::Compat::kNone); },
         "semantics: none (sigel's) or sigel-1.3 (SIGEL 1.3's where they differ; docs/vm.md)")
      ->check(CLI::IsMember(std::vector<std::string>(vm::kCompats.names.begin(), vm::kCompats.names.end())))
      ->default_str(std::string(vm::CompatName(vm::Compat::kNone)));
}

void AddControllerOptions(CLI::App& cmd, vm::ControllerDef& def) {
  cmd.add_option("--registers", def.registers, "number of registers (1..32)")->capture_default_str();
  cmd.add_option("--register-bits", def.register_bits, "register width in bits (1..16)")->capture_default_str();
  cmd.add_option("--max-delay-ms", def.max_delay_ms, "cap of DELAY's wait in ms")->capture_default_str();
  cmd.add_option("--instruction-time", def.instruction_time, "duration of an instruction, s")->capture_default_str();
  cmd.add_option("--move-time", def.move_time, "duration of MOVE, s")->capture_default_str();
  AddCompatOption(cmd, def);
}

struct VmRunOptions {
  std::string program;
  vm::ControllerDef def;
  double duration = 2.0;
  double timestep = sim::kDefaultTimestep;
  int sensors = 4;
  int actuators = 4;
  bool strip = false;
};

// synthetic readings, one slow sine per channel, so that SENSE has something to read
void SyntheticSensors(double t, std::vector<double>& out) {
  for (std::size_t c = 0; c < out.size(); ++c) {
    const double hz = 0.5 + 0.25 * static_cast<double>(c);
    out[c] = 0.5 + 0.5 * std::sin(2.0 * std::numbers::pi * hz * t);
  }
}

void RunProgram(const VmRunOptions& o) {
  try {
    vm::Validate(o.def);
  } catch (const InputError& e) {
    throw e.Within("controller", "command line");
  }
  if (o.timestep <= 0.0 || !std::isfinite(o.timestep)) throw InputError("--timestep must be a positive duration");
  if (o.duration < 0.0 || !std::isfinite(o.duration)) throw InputError("--duration must be 0 or more seconds");
  // as an experiment's episode: a bound on the work, checked as a product
  if (o.duration / o.timestep > kMaxVmSteps) {
    throw InputError(fmt::format("--duration {} s at --timestep {} s is {:.3g} steps; at most {:.0e}", o.duration,
                                 o.timestep, o.duration / o.timestep, kMaxVmSteps));
  }
  if (o.sensors < 0 || o.actuators < 0 || o.sensors > kMaxChannels || o.actuators > kMaxChannels) {
    throw InputError(fmt::format("--sensors and --actuators must be in 0..{}", kMaxChannels));
  }
  const vm::Program program = vm::LoadProgramFile(o.program, o.def);
  const vm::DecodedProgram decoded = o.strip ? vm::DecodeEffective(program, o.def) : vm::Decode(program, o.def);
  const vm::Ticks step = vm::SecondsToTicks(o.timestep);
  const vm::Ticks end = vm::SecondsToTicks(o.duration);
  std::vector<double> sensors(static_cast<std::size_t>(o.sensors));
  std::vector<vm::ActuatorCommand> commands(decoded.MaxCommandsPerRun(step));

  fmt::print("program {}: {} lines ({} run), {} sensors (synthetic sines), {} actuators, step {} s\n", o.program,
             program.size(), decoded.code.size(), o.sensors, o.actuators, o.timestep);
  vm::Machine machine;
  machine.Reset(decoded);
  std::size_t total = 0;
  while (machine.now() < end) {
    SyntheticSensors(vm::TicksToSeconds(machine.now()), sensors);
    const std::size_t n = machine.Run(decoded, step, sensors, o.actuators, commands);
    for (std::size_t i = 0; i < n; ++i) {
      fmt::print("t={:.4f} s  MOVE actuator {}  value {:+.4f}\n", vm::TicksToSeconds(commands[i].time),
                 commands[i].actuator, commands[i].value);
    }
    total += n;
  }
  fmt::print("{} actuator commands, {} instructions executed in {} s simulated\n", total, machine.executed(),
             o.duration);
}

struct AnalyseOptions {
  std::string program;
  vm::ControllerDef def;
};

void AnalyseProgram(const AnalyseOptions& o) {
  if (o.def.registers < 1 || o.def.registers > vm::kMaxRegisters) throw InputError("--registers must be in 1..32");
  const vm::Program program = vm::LoadProgramFile(o.program, o.def);
  const vm::EffectiveCode analysis = vm::AnalyseEffectiveCode(program, o.def);
  fmt::print("{}", vm::FormatProgramMarked(program, analysis.effective));
  fmt::print("# effective: {} of {} lines\n", analysis.count, program.size());
}

struct GenerateOptions {
  std::string seed = "1";  // read here: CLI11 would wrap -1 round to 2^64 - 1
  std::size_t min_length = 100;
  std::size_t max_length = 1000;
  std::string language = "all";
  std::string binary_out;
};

void GenerateProgram(const GenerateOptions& o) {
  if (o.min_length > o.max_length) throw InputError("--min-length must not exceed --max-length");
  if (o.max_length > kMaxGeneratedLines) {
    throw InputError(fmt::format("--max-length {}: at most {} lines (an experiment's longest program)", o.max_length,
                                 kMaxGeneratedLines));
  }
  const vm::Language language = o.language == "sigel" ? vm::Language::SigelWalking() : vm::Language::AllInstructions();
  Rng rng(ParseSeed(o.seed));
  const vm::Program program = vm::RandomProgram(language, o.min_length, o.max_length, rng);
  if (o.binary_out.empty()) {
    fmt::print("{}", vm::FormatProgram(program));
    return;
  }
  const std::vector<std::uint8_t> bytes = vm::EncodeProgram(program);
  CheckOutputPath(o.binary_out, "the program");
  WriteTextFile(o.binary_out, std::string(bytes.begin(), bytes.end()));
}

}  // namespace

void AddVmCommands(CLI::App& app) {
  CLI::App* vm_cmd = app.add_subcommand("vm", "run, analyse and generate controller programs (no physics)");
  vm_cmd->require_subcommand(1);

  auto run = std::make_shared<VmRunOptions>();
  CLI::App* run_cmd = vm_cmd->add_subcommand("run", "run a program on the VM and print its actuator commands");
  run_cmd->add_option("program", run->program, "program text file")->required();
  run_cmd->add_option("--duration", run->duration, "simulated seconds (at most 5e7 steps)")->capture_default_str();
  run_cmd->add_option("--timestep", run->timestep, "seconds of budget per step")->capture_default_str();
  run_cmd->add_option("--sensors", run->sensors, "number of sensor channels, 0..10000")->capture_default_str();
  run_cmd->add_option("--actuators", run->actuators, "number of actuators, 0..10000")->capture_default_str();
  run_cmd->add_flag("--strip", run->strip, "run with the introns stripped (same commands, same times)");
  AddControllerOptions(*run_cmd, run->def);
  run_cmd->callback([run] { RunProgram(*run); });

  auto analyse = std::make_shared<AnalyseOptions>();
  CLI::App* analyse_cmd = vm_cmd->add_subcommand("analyse", "print a program with its introns marked");
  analyse_cmd->add_option("program", analyse->program, "program text file")->required();
  analyse_cmd->add_option("--registers", analyse->def.registers, "number of registers")->capture_default_str();
  AddCompatOption(*analyse_cmd, analyse->def);
  analyse_cmd->callback([analyse] { AnalyseProgram(*analyse); });

  auto generate = std::make_shared<GenerateOptions>();
  CLI::App* gen_cmd = vm_cmd->add_subcommand("generate", "print a random program");
  gen_cmd->add_option("--seed", generate->seed, "random seed, 0..18446744073709551615")->capture_default_str();
  gen_cmd->add_option("--min-length", generate->min_length, "fewest lines")->capture_default_str();
  gen_cmd->add_option("--max-length", generate->max_length, "most lines, at most 100000")->capture_default_str();
  gen_cmd->add_option("--language", generate->language, "all (weight 1000 each) or sigel (SIGEL's walking set)")
      ->check(CLI::IsMember({"all", "sigel"}))
      ->capture_default_str();
  gen_cmd->add_option("--binary", generate->binary_out, "write the compact binary form to this file instead");
  gen_cmd->callback([generate] { GenerateProgram(*generate); });
}

}  // namespace sigel::app
