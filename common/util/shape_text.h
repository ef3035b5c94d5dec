#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

// Sizes as they appear in error messages, one spelling for every library.

namespace skyshield::util {

/// "R x C" for a matrix or vector expression.
template <typename Derived>
std::string ShapeText(const Eigen::EigenBase<Derived>& m) {
  return std::to_string(m.rows()) + " x " + std::to_string(m.cols());
}

/// "[a, b, c]" for a list of layer or tensor sizes.
std::string ShapeText(const std::vector<int>& sizes);

}  // namespace skyshield::util
