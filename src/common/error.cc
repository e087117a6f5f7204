#include "sigel/common/error.h"

#include <string>

namespace sigel {

ParseError::ParseError(const std::string& source, int line, int column, const std::string& message)
    : InputError(source + ":" + std::to_string(line) + ":" + std::to_string(column) + ": " + message),
      line_(line),
      column_(column) {}

}  // namespace sigel
