// libFuzzer target: robot models. The input is written as an MJCF file (or, when it starts with
// "<robot", a URDF file) and loaded as sigel loads a model: preparation, compilation, settle.
// Any input loads or gives InputError; a loaded robot runs a short episode.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>

#include "sigel/common/error.h"
#include "sigel/sim/episode.h"
#include "sigel/sim/robot.h"
#include "sigel/vm/decoded_program.h"
#include "sigel/vm/program_text.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  static const std::filesystem::path dir = [] {
    auto d = std::filesystem::temp_directory_path() / ("sigel-model-fuzz-" + std::to_string(::getpid()));
    std::filesystem::create_directories(d);
    return d;
  }();
  const std::filesystem::path file = dir / (text.starts_with("<robot") ? "model.urdf" : "model.xml");
  std::ofstream(file, std::ios::binary | std::ios::trunc).write(text.data(), static_cast<std::streamsize>(size));
  try {
    sigel::sim::RobotDef def;
    def.model = file.string();
    def.settle_time = 0.2;
    const sigel::sim::Robot robot = sigel::sim::Robot::Load(def);
    sigel::sim::Episode episode(robot);
    sigel::sim::SimulationDef sim;
    sim.duration = 0.05;
    static const sigel::vm::DecodedProgram program =
        sigel::vm::Decode(sigel::vm::ParseProgram("LOAD 0,90\nMOVE 1\nSENSE 2\nMOVE 2\n"), {});
    episode.Run(robot, program, sim, sigel::sim::FitnessDef{});
  } catch (const sigel::InputError&) {
  }
  std::filesystem::remove(file);
  return 0;
}
