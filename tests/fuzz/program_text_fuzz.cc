// libFuzzer target: SIGEL program text. Any input parses or gives InputError; what parses
// formats to text that parses back to the same program.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "sigel/common/error.h"
#include "sigel/vm/program_text.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  sigel::vm::Program program;
  try {
    program = sigel::vm::ParseProgram(text, "fuzz");
  } catch (const sigel::InputError&) {
    return 0;
  }
  if (!(sigel::vm::ParseProgram(sigel::vm::FormatProgram(program), "formatted") == program)) std::abort();
  return 0;
}
