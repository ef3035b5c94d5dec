#include "util/shape_text.h"

namespace skyshield::util {

std::string ShapeText(const std::vector<int>& sizes) {
  std::string s = "[";
  for (size_t i = 0; i < sizes.size(); ++i) {
    if (i > 0) s += ", ";
    s += std::to_string(sizes[i]);
  }
  return s + "]";
}

}  // namespace skyshield::util
