// JSON as text that never throws: strings that are not UTF-8 (file names, a request's bytes)
// have their bad bytes replaced by U+FFFD instead of making nlohmann::json's dump() throw.
#pragma once

#include <string>

namespace sigel {

template <class Json>
std::string JsonText(const Json& j) {
  return j.dump(-1, ' ', false, Json::error_handler_t::replace);
}

}  // namespace sigel
