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

/// Bad data at a boundary (a config file, a JSON case, a CSV line, a CLI argument). Tools map it to exit
/// code 2. Two spellings: a field of structured input names the field, e.g.
/// `field 'state[3]': expected a finite number, got "nan"`; a whole file names the file, e.g.
/// `/tmp/run: is a directory` (a file is not a field).
class InputError : public BadInput {
 public:
  InputError(const std::string& field, const std::string& problem)
      : BadInput("field '" + field + "': " + problem), field_(field) {}
  const std::string& field() const { return field_; }

  /// An error about the file or stream `path` as a whole: "<path>: <problem>".
  static InputError ForFile(const std::string& path, const std::string& problem) {
    return InputError(path, path + ": " + problem, Message{});
  }
  /// This error as found in the file `path`: "<path>: field 'x': <problem>"; field() is unchanged.
  InputError InFile(const std::string& path) const { return InputError(field_, path + ": " + what(), Message{}); }

 private:
  struct Message {};
  InputError(const std::string& field, const std::string& message, Message) : BadInput(message), field_(field) {}
  std::string field_;
};

}  // namespace skyshield::util
