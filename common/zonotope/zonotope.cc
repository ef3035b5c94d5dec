#include "zonotope/zonotope.h"

#include <stdexcept>
#include <string>
#include <utility>

namespace skyshield::zonotope {
namespace {

void RequireDirection(const char* what, const Eigen::Ref<const Eigen::VectorXd>& d, int n) {
  if (d.size() != n) {
    throw std::invalid_argument(std::string(what) + ": vector has size " + std::to_string(d.size()) +
                                ", zonotope has dimension " + std::to_string(n));
  }
  if (!d.allFinite()) {
    throw std::invalid_argument(std::string(what) + ": vector has a non-finite entry");
  }
}

}  // namespace

Zonotope::Zonotope(Eigen::VectorXd center, Eigen::MatrixXd generators)
    : center_(std::move(center)), generators_(std::move(generators)) {
  if (center_.size() == 0) {
    throw std::invalid_argument("Zonotope: dimension must be at least 1, got an empty center");
  }
  if (generators_.rows() != center_.size()) {
    throw std::invalid_argument("Zonotope: generators have " + std::to_string(generators_.rows()) +
                                " rows but the center has size " + std::to_string(center_.size()));
  }
  if (!center_.allFinite()) {
    throw std::invalid_argument("Zonotope: non-finite center");
  }
  if (!generators_.allFinite()) {
    throw std::invalid_argument("Zonotope: non-finite generator entry");
  }
}

Zonotope Zonotope::FromPoint(const Eigen::VectorXd& p) { return Zonotope(p, Eigen::MatrixXd(p.size(), 0)); }

Zonotope Zonotope::FromBox(const Box& b) {
  const Eigen::VectorXd r = b.radius();
  const int n = b.dimension();
  int nonzero = 0;
  for (int i = 0; i < n; ++i) nonzero += r[i] > 0.0 ? 1 : 0;
  Eigen::MatrixXd G = Eigen::MatrixXd::Zero(n, nonzero);
  int column = 0;
  for (int i = 0; i < n; ++i) {
    if (r[i] > 0.0) G(i, column++) = r[i];
  }
  return Zonotope(b.center(), std::move(G));
}

Zonotope Zonotope::LinearMap(const Eigen::Ref<const Eigen::MatrixXd>& M) const {
  if (M.cols() != dimension() || M.rows() == 0) {
    throw std::invalid_argument("Zonotope::LinearMap: matrix is " + std::to_string(M.rows()) + "x" +
                                std::to_string(M.cols()) + ", expected m x " + std::to_string(dimension()) +
                                " with m >= 1");
  }
  if (!M.allFinite()) {
    throw std::invalid_argument("Zonotope::LinearMap: matrix has a non-finite entry");
  }
  return Zonotope(M * center_, M * generators_);
}

Zonotope Zonotope::Translate(const Eigen::Ref<const Eigen::VectorXd>& t) const {
  RequireDirection("Zonotope::Translate", t, dimension());
  return Zonotope(center_ + t, generators_);
}

Zonotope Zonotope::MinkowskiSum(const Zonotope& other) const {
  if (other.dimension() != dimension()) {
    throw std::invalid_argument("Zonotope::MinkowskiSum: dimensions differ, " + std::to_string(dimension()) +
                                " vs " + std::to_string(other.dimension()));
  }
  Eigen::MatrixXd G(dimension(), num_generators() + other.num_generators());
  G << generators_, other.generators_;
  return Zonotope(center_ + other.center_, std::move(G));
}

Zonotope Zonotope::Project(const std::vector<int>& dims) const {
  if (dims.empty()) {
    throw std::invalid_argument("Zonotope::Project: empty list of coordinates");
  }
  const int m = static_cast<int>(dims.size());
  Eigen::VectorXd c(m);
  Eigen::MatrixXd G(m, num_generators());
  for (int i = 0; i < m; ++i) {
    if (dims[i] < 0 || dims[i] >= dimension()) {
      throw std::invalid_argument("Zonotope::Project: coordinate " + std::to_string(dims[i]) + " outside [0, " +
                                  std::to_string(dimension()) + ")");
    }
    c[i] = center_[dims[i]];
    G.row(i) = generators_.row(dims[i]);
  }
  return Zonotope(std::move(c), std::move(G));
}

Box Zonotope::IntervalHull() const {
  // r_i = Σ_j |G_ij|.
  const Eigen::VectorXd r = generators_.cwiseAbs().rowwise().sum();
  return Box(center_ - r, center_ + r);
}

double Zonotope::SupportFunction(const Eigen::Ref<const Eigen::VectorXd>& d) const {
  RequireDirection("Zonotope::SupportFunction", d, dimension());
  // h(d) = d·c + Σ_i |d·g_i|.
  return d.dot(center_) + (d.transpose() * generators_).cwiseAbs().sum();
}

Eigen::VectorXd Zonotope::SupportPoint(const Eigen::Ref<const Eigen::VectorXd>& d) const {
  RequireDirection("Zonotope::SupportPoint", d, dimension());
  // ξ*_i = sign(d·g_i).
  const Eigen::VectorXd xi = (generators_.transpose() * d).array().sign().matrix();
  return center_ + generators_ * xi;
}

}  // namespace skyshield::zonotope
