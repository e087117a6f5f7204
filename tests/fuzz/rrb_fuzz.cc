// libFuzzer target: SIGEL 1.3's .rrb robots. Any input reads or gives InputError.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "sigel/common/error.h"
#include "sigel/sigel13/rrb_robot.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    sigel::sigel13::ParseRrb(std::string_view(reinterpret_cast<const char*>(data), size), "fuzz.rrb");
  } catch (const sigel::InputError&) {
  }
  return 0;
}
