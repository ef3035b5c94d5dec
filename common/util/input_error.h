#pragma once

#include <stdexcept>
#include <string>

namespace skyshield::util {

/// The user's input was wrong (arguments, a config or scenario file, a case): every executable maps it to exit
/// code 2 (util::RunMain). Its message is the whole reason, framed for the user (a field, a file:line:column),
/// never a library's raw text.
class BadInput : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Bad data at a boundary (a config file, a JSON case, a CSV line, a CLI argument): names the field, e.g.
/// `field 'state[3]': expected a finite number, got "nan"`. Tools map it to exit code 2.
class InputError : public BadInput {
 public:
  InputError(const std::string& field, const std::string& problem)
      : BadInput("field '" + field + "': " + problem), field_(field) {}
  const std::string& field() const { return field_; }

 private:
  std::string field_;
};

}  // namespace skyshield::util
