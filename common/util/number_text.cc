#include "util/number_text.h"

#include <sstream>

namespace skyshield::util {

std::string ExactNumberText(double v) {
  std::ostringstream out;
  out.precision(17);
  out << v;
  return out.str();
}

}  // namespace skyshield::util
