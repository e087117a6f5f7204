// libFuzzer target: SIGEL program text. Any input parses or gives InputError, strictly and as
// SIGEL 1.3's blocks and lines under both profiles; what parses strictly formats to text that
// parses back to the same program, and every program read under the profile decodes.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string_view>
#include <vector>

#include "sigel/common/error.h"
#include "sigel/vm/decoded_program.h"
#include "sigel/vm/program_text.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  for (const sigel::vm::Compat compat : {sigel::vm::Compat::kNone, sigel::vm::Compat::kSigel13}) {
    sigel::vm::ControllerDef def;
    def.compat = compat;
    def.registers = 6;  // not a power of two: the unsigned designator rule differs
    try {
      for (const sigel::vm::Program& p : sigel::vm::ParsePrograms(text, "fuzz", def)) sigel::vm::Decode(p, def);
    } catch (const sigel::InputError&) {
    }
  }
  sigel::vm::Program program;
  try {
    program = sigel::vm::ParseProgram(text, "fuzz");
  } catch (const sigel::InputError&) {
    return 0;
  }
  if (!(sigel::vm::ParseProgram(sigel::vm::FormatProgram(program), "formatted") == program)) std::abort();
  return 0;
}
