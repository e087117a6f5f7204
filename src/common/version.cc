#include "sigel/common/version.h"

#include <string>

namespace sigel {

std::string Version() { return SIGEL_VERSION; }

std::string VersionLine() { return std::string("sigel ") + SIGEL_VERSION; }

}  // namespace sigel
