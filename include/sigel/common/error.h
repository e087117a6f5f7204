// Errors for bad user input (tier 2 of the error tiers, docs/development.md): thrown while
// loading, never in a hot loop. An error carries where it is as fields (the source, the key, the
// line and column) beside its message, so a front end (the dashboard's API) can point at the
// field without reading the text back.
#pragma once

#include <stdexcept>
#include <string>
#include <utility>

namespace sigel {

// --- where an error is ------------------------------------------------------

struct ErrorSite {
  std::string source;  // a file, "command line", ...; "" = not known
  std::string key;     // "evolution.population", "--threads", ...; "" = none
  int line = 0;        // 1-based; 0 = not known
  int column = 0;

  static ErrorSite Key(std::string k) {
    ErrorSite s;
    s.key = std::move(k);
    return s;
  }
};

// --- bad input --------------------------------------------------------------

// any input a user gave that sigel cannot accept. what() reads "SOURCE:LINE: KEY: MESSAGE" with
// the parts that are known (a bare message when none is)
class InputError : public std::runtime_error {
 public:
  explicit InputError(const std::string& message);
  InputError(ErrorSite site, const std::string& message);

  const ErrorSite& site() const { return site_; }
  const std::string& key() const { return site_.key; }
  int line() const { return site_.line; }
  int column() const { return site_.column; }
  // the message without its site
  const std::string& message() const { return message_; }

  // the same error with the parts of `outer` it does not know yet: a key below a section
  // ("population" in "evolution" reads "evolution.population"), then the source and line
  InputError Within(const std::string& section, const std::string& source, int line = 0, int column = 0) const;

 protected:
  InputError(ErrorSite site, std::string message, const std::string& what);

 private:
  ErrorSite site_;
  std::string message_;
};

// an error at a position of a text: what() reads "SOURCE:LINE:COLUMN: MESSAGE"
class ParseError : public InputError {
 public:
  ParseError(const std::string& source, int line, int column, const std::string& message);
};

}  // namespace sigel
