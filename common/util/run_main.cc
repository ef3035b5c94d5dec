#include "util/run_main.h"

#include <exception>
#include <iostream>
#include <stdexcept>

#include "util/input_error.h"

namespace skyshield::util {

int RunMain(const std::string& program, const std::function<int()>& body, std::ostream& err) {
  try {
    return body();
  } catch (const BadInput& e) {
    err << program << ": " << e.what() << '\n';
    return kExitBadInput;
  } catch (const std::invalid_argument& e) {
    err << program << ": " << e.what() << '\n';
    return kExitBadInput;
  } catch (const std::exception& e) {
    err << program << ": " << e.what() << '\n';
    return kExitFailure;
  } catch (...) {
    err << program << ": unknown exception\n";
    return kExitFailure;
  }
}

int RunMain(const std::string& program, const std::function<int()>& body) { return RunMain(program, body, std::cerr); }

}  // namespace skyshield::util
