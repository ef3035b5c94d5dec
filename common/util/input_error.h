#pragma once

#include <stdexcept>
#include <string>

namespace skyshield::util {

/// Bad data at a boundary (a config file, a JSON case, a CSV line, a CLI argument): names the field, e.g.
/// `field 'state[3]': expected a finite number, got "nan"`. Tools map it to exit code 2.
class InputError : public std::runtime_error {
 public:
  InputError(const std::string& field, const std::string& problem)
      : std::runtime_error("field '" + field + "': " + problem), field_(field) {}
  const std::string& field() const { return field_; }

 private:
  std::string field_;
};

}  // namespace skyshield::util
