#include "zonotope/order_reduction.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <string>
#include <vector>

namespace skyshield::zonotope {

Zonotope ReduceOrderGirard(const Zonotope& z, double max_order) {
  if (!(max_order >= 1.0)) {
    throw std::invalid_argument("ReduceOrderGirard: max_order must be >= 1, got " + std::to_string(max_order));
  }
  const int n = z.dimension();
  const int n_g = z.num_generators();
  if (static_cast<double>(n_g) <= max_order * n) return z;

  const Eigen::MatrixXd& G = z.generators();
  // Here max_order · n < n_g, so the count of kept generators is finite and below n_g.
  const int kept = std::max(0, static_cast<int>(std::floor(n * (max_order - 1.0))));
  // Girard 2005: rank generators by ‖g‖_1 − ‖g‖_∞.
  std::vector<double> score(n_g);
  for (int j = 0; j < n_g; ++j) score[j] = G.col(j).lpNorm<1>() - G.col(j).lpNorm<Eigen::Infinity>();
  std::vector<int> order(n_g);
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return score[a] < score[b]; });
  const int boxed = n_g - kept;

  // Interval hull of the boxed part: r_i = Σ_{j boxed} |G_ij|.
  Eigen::VectorXd r = Eigen::VectorXd::Zero(n);
  for (int k = 0; k < boxed; ++k) r += G.col(order[k]).cwiseAbs();
  int box_columns = 0;
  for (int i = 0; i < n; ++i) box_columns += r[i] > 0.0 ? 1 : 0;

  // Kept generators in their original order, then the box.
  std::vector<int> kept_columns(order.begin() + boxed, order.end());
  std::sort(kept_columns.begin(), kept_columns.end());
  Eigen::MatrixXd G_red = Eigen::MatrixXd::Zero(n, kept + box_columns);
  for (int k = 0; k < kept; ++k) G_red.col(k) = G.col(kept_columns[k]);
  int column = kept;
  for (int i = 0; i < n; ++i) {
    if (r[i] > 0.0) G_red(i, column++) = r[i];
  }
  return Zonotope(z.center(), std::move(G_red));
}

}  // namespace skyshield::zonotope
