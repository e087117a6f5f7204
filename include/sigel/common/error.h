// Errors for bad user input (tier 2 of DESIGN.md §7): thrown while loading, never in a hot loop.
#pragma once

#include <stdexcept>
#include <string>

namespace sigel {

// --- bad input --------------------------------------------------------------

// any input a user gave that sigel cannot accept; what() names the file, line or key
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// an error at a position of a text: what() reads "SOURCE:LINE:COLUMN: MESSAGE"
class ParseError : public InputError {
 public:
  ParseError(const std::string& source, int line, int column, const std::string& message);

  int line() const { return line_; }
  int column() const { return column_; }

 private:
  int line_;
  int column_;
};

}  // namespace sigel
