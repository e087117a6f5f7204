#include "sigel/common/error.h"

#include <string>
#include <utility>

#include <fmt/format.h>

namespace sigel {

namespace {

std::string Describe(const ErrorSite& site, const std::string& message) {
  std::string out;
  if (!site.source.empty()) {
    out = site.line > 0 ? fmt::format("{}:{}: ", site.source, site.line) : fmt::format("{}: ", site.source);
  }
  if (!site.key.empty()) out += fmt::format("{}: ", site.key);
  return out + message;
}

}  // namespace

InputError::InputError(const std::string& message) : std::runtime_error(message), message_(message) {}

InputError::InputError(ErrorSite site, const std::string& message)
    : std::runtime_error(Describe(site, message)), site_(std::move(site)), message_(message) {}

InputError::InputError(ErrorSite site, std::string message, const std::string& what)
    : std::runtime_error(what), site_(std::move(site)), message_(std::move(message)) {}

InputError InputError::Within(const std::string& section, const std::string& source, int line, int column) const {
  ErrorSite site = site_;
  if (!section.empty() && !site.key.empty()) site.key = section + "." + site.key;
  if (!site.source.empty()) return {site, message_, what()};  // placed already
  site.source = source;
  if (site.line == 0) {
    site.line = line;
    site.column = column;
  }
  return {site, message_};
}

ParseError::ParseError(const std::string& source, int line, int column, const std::string& message)
    : InputError({source, "", line, column}, message, fmt::format("{}:{}:{}: {}", source, line, column, message)) {}

}  // namespace sigel
