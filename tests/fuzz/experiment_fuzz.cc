// libFuzzer target: experiment files. Any input loads or gives InputError; what loads formats
// to text that loads back to the same resolved experiment.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "sigel/common/error.h"
#include "sigel/config/experiment.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  std::string formatted;
  try {
    formatted = sigel::config::FormatExperiment(sigel::config::ParseExperiment(text, "fuzz.toml"));
  } catch (const sigel::InputError&) {
    return 0;
  }
  if (sigel::config::FormatExperiment(sigel::config::ParseExperiment(formatted, "formatted")) != formatted)
    std::abort();
  return 0;
}
