// The version of sigel, from the CMake project (one place to change it).
#pragma once

#include <string>

namespace sigel {

// "0.1.0"
std::string Version();
// "sigel 0.1.0"
std::string VersionLine();

}  // namespace sigel
