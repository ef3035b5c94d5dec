#include "zonotope/halfspace_representation.h"

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/SVD>

namespace skyshield::zonotope {
namespace {

// Singular values below kRankTol · σ_max count as zero.
constexpr double kRankTol = 1e-12;
// Two unit generator directions closer than this (∞-norm, up to sign) are merged.
constexpr double kParallelTol = 1e-13;

double Binomial(int n, int k) {
  if (k < 0 || k > n) return 0.0;
  double result = 1.0;
  for (int i = 1; i <= k; ++i) result = result * (n - k + i) / i;
  return result;
}

// Unit directions of the columns of D (r × k), one per class of parallel columns, sign-normalised.
Eigen::MatrixXd DistinctDirections(const Eigen::MatrixXd& D) {
  std::vector<Eigen::VectorXd> kept;
  for (Eigen::Index j = 0; j < D.cols(); ++j) {
    const double norm = D.col(j).norm();
    if (!(norm > 0.0)) continue;
    Eigen::VectorXd u = D.col(j) / norm;
    Eigen::Index largest = 0;
    u.cwiseAbs().maxCoeff(&largest);
    if (u[largest] < 0.0) u = -u;
    bool duplicate = false;
    for (const Eigen::VectorXd& v : kept) {
      if ((u - v).lpNorm<Eigen::Infinity>() <= kParallelTol) {
        duplicate = true;
        break;
      }
    }
    if (!duplicate) kept.push_back(std::move(u));
  }
  Eigen::MatrixXd out(D.rows(), static_cast<Eigen::Index>(kept.size()));
  for (std::size_t j = 0; j < kept.size(); ++j) out.col(static_cast<Eigen::Index>(j)) = kept[j];
  return out;
}

// Calls visit(d) for the unit normal d ∈ R^r of every linearly independent (r−1)-subset of the columns of U.
template <typename Visit>
void ForEachSubsetNormal(const Eigen::MatrixXd& U, Visit&& visit) {
  const int r = static_cast<int>(U.rows());
  const int k = static_cast<int>(U.cols());
  if (r == 1) {
    visit(Eigen::VectorXd::Ones(1));
    return;
  }
  if (r == 2) {
    for (int i = 0; i < k; ++i) visit(Eigen::Vector2d(-U(1, i), U(0, i)).normalized().eval());
    return;
  }
  if (r == 3) {
    for (int i = 0; i < k; ++i) {
      for (int j = i + 1; j < k; ++j) {
        const Eigen::Vector3d a = U.col(i);
        const Eigen::Vector3d b = U.col(j);
        const Eigen::Vector3d n = a.cross(b);
        // The columns are unit vectors: |a × b| = |sin angle|.
        if (n.norm() > kRankTol) visit(Eigen::VectorXd(n.normalized()));
      }
    }
    return;
  }
  // General r: the left singular vector of the r × (r−1) subset for its missing singular value.
  std::vector<int> subset(r - 1);
  for (int i = 0; i < r - 1; ++i) subset[i] = i;
  Eigen::MatrixXd A(r, r - 1);
  while (true) {
    for (int i = 0; i < r - 1; ++i) A.col(i) = U.col(subset[i]);
    Eigen::JacobiSVD<Eigen::MatrixXd> svd(A, Eigen::ComputeFullU);
    const Eigen::VectorXd& s = svd.singularValues();
    if (s[r - 2] > kRankTol * s[0]) visit(Eigen::VectorXd(svd.matrixU().col(r - 1)));
    // Next subset in lexicographic order.
    int i = r - 2;
    while (i >= 0 && subset[i] == k - (r - 1) + i) --i;
    if (i < 0) break;
    ++subset[i];
    for (int j = i + 1; j < r - 1; ++j) subset[j] = subset[j - 1] + 1;
  }
}

}  // namespace

HalfspaceRepresentation ComputeHalfspaceRepresentation(const Zonotope& z, double max_candidates) {
  const int n = z.dimension();
  const Eigen::MatrixXd& G = z.generators();
  HalfspaceRepresentation h;

  // Rank and bases of span(G) (first r columns of U) and its complement.
  int r = 0;
  Eigen::MatrixXd U_span;
  if (G.cols() > 0 && G.cwiseAbs().maxCoeff() > 0.0) {
    Eigen::JacobiSVD<Eigen::MatrixXd> svd(G, Eigen::ComputeFullU);
    const Eigen::VectorXd& s = svd.singularValues();
    for (Eigen::Index i = 0; i < s.size(); ++i) r += s[i] > kRankTol * s[0] ? 1 : 0;
    if (r == n) {
      U_span = Eigen::MatrixXd::Identity(n, n);
    } else {
      U_span = svd.matrixU().leftCols(r);
      h.flat_normals = svd.matrixU().rightCols(n - r);
    }
  } else {
    h.flat_normals = Eigen::MatrixXd::Identity(n, n);
  }
  h.rank = r;
  if (r < n) h.flat_offsets = h.flat_normals.transpose() * z.center();
  if (r == 0) {
    h.facet_normals.resize(n, 0);
    h.facet_offsets.resize(0);
    return h;
  }

  const Eigen::MatrixXd directions = DistinctDirections(U_span.transpose() * G);
  const double candidates = Binomial(static_cast<int>(directions.cols()), r - 1);
  if (candidates > max_candidates) {
    throw std::invalid_argument("ComputeHalfspaceRepresentation: " + std::to_string(candidates) +
                                " generator subsets (rank " + std::to_string(r) + ", " +
                                std::to_string(directions.cols()) + " distinct generators) exceed the limit " +
                                std::to_string(max_candidates));
  }
  std::vector<Eigen::VectorXd> normals;
  ForEachSubsetNormal(directions, [&](const Eigen::VectorXd& d_span) {
    Eigen::VectorXd d = U_span * d_span;
    d.normalize();
    normals.push_back(d);
    normals.push_back(-d);
  });
  h.facet_normals.resize(n, static_cast<Eigen::Index>(normals.size()));
  h.facet_offsets.resize(static_cast<Eigen::Index>(normals.size()));
  for (std::size_t j = 0; j < normals.size(); ++j) {
    const auto col = static_cast<Eigen::Index>(j);
    h.facet_normals.col(col) = normals[j];
    h.facet_offsets[col] = z.SupportFunction(normals[j]);
  }
  return h;
}

}  // namespace skyshield::zonotope
