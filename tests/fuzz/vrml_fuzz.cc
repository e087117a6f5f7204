// libFuzzer target: VRML 2.0 link meshes (SIGEL 1.3's .wrl). Any input reads or gives InputError.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "sigel/common/error.h"
#include "sigel/sigel13/vrml_mesh.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    sigel::sigel13::ParseVrmlMesh(std::string_view(reinterpret_cast<const char*>(data), size), "fuzz.wrl");
  } catch (const sigel::InputError&) {
  }
  return 0;
}
