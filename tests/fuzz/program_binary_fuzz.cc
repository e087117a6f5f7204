// libFuzzer target: the binary program form (store rows, --binary files). Any input decodes or
// gives InputError; what decodes encodes back to the same bytes' program.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <span>

#include "sigel/common/error.h"
#include "sigel/vm/program_binary.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  sigel::vm::Program program;
  try {
    program = sigel::vm::DecodeProgramBytes(std::span(data, size), "fuzz");
  } catch (const sigel::InputError&) {
    return 0;
  }
  if (!(sigel::vm::DecodeProgramBytes(sigel::vm::EncodeProgram(program), "encoded") == program)) std::abort();
  return 0;
}
