// An error answer of the dashboard API: an HTTP status and the contract's JSON body
// {"error", "field", "line"} (docs/dashboard-api.md, Errors).
#pragma once

#include <stdexcept>
#include <string>

namespace sigel::server {

class ApiError : public std::runtime_error {
 public:
  ApiError(int status, const std::string& message, std::string field = "", int line = 0)
      : std::runtime_error(message), status_(status), field_(std::move(field)), line_(line) {}

  int status() const { return status_; }
  const std::string& field() const { return field_; }  // "section.key", or empty
  int line() const { return line_; }                   // 0 = none

 private:
  int status_;
  std::string field_;
  int line_;
};

// the JSON body of an error
std::string ErrorBody(const std::string& message, const std::string& field = "", int line = 0);

}  // namespace sigel::server
