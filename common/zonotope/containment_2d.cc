// The exact 2-D containment kernel: a 2-D zonotope is a polygon whose facet normals are the generators rotated
// by 90° (Althoff, Stursberg & Buss 2010, Thm. 2.1), so Z ⊆ Ω iff h_Z(a) ≤ h_Ω(a) for each of them, both signs.
// Written as plain loops over the raw columns: this runs ~100 times per shield decision.

#include <cmath>
#include <limits>

#include "zonotope/containment_internal.h"

namespace skyshield::zonotope::internal {
namespace {

// Outer generators all within |sin angle| ≤ kFlatSine of the longest make a segment.
constexpr double kFlatSine = 1e-12;

// Σ_j |a·g_j| over the columns of a 2 × m block.
inline double SumAbsDot(double ax, double ay, const double* g, Eigen::Index stride, int m) {
  double s = 0.0;
  for (int j = 0; j < m; ++j) s += std::abs(ax * g[j * stride] + ay * g[j * stride + 1]);
  return s;
}

// Keeps the direction ±(ax, ay) (unit) whose difference h_in − h_out is the largest so far.
inline void Consider(Result2D& r, double& best, double difference, double offset, double ax, double ay) {
  if (difference > best) {
    best = difference;
    const double sign = offset >= 0.0 ? 1.0 : -1.0;
    r.dx = sign * ax;
    r.dy = sign * ay;
  }
}

}  // namespace

Result2D Check2D(double icx, double icy, const double* ig, Eigen::Index istride, int m, double ocx, double ocy,
                 const double* og, Eigen::Index ostride, int k, double facet_margin, double flat_slack) {
  Result2D r;
  const double dcx = icx - ocx;
  const double dcy = icy - ocy;
  double best = -std::numeric_limits<double>::infinity();

  // The longest outer generator.
  int ref = -1;
  double ref_n2 = 0.0;
  for (int j = 0; j < k; ++j) {
    const double gx = og[j * ostride];
    const double gy = og[j * ostride + 1];
    const double n2 = gx * gx + gy * gy;
    if (n2 > ref_n2) {
      ref_n2 = n2;
      ref = j;
    }
  }

  if (ref < 0) {
    // Outer is the point {oc}: along ±e_x, ±e_y, h_in − h_out = |Δc| + Σ|g| must be ≤ flat_slack.
    double sx = 0.0;
    double sy = 0.0;
    for (int j = 0; j < m; ++j) {
      sx += std::abs(ig[j * istride]);
      sy += std::abs(ig[j * istride + 1]);
    }
    const double vx = std::abs(dcx) + sx;
    const double vy = std::abs(dcy) + sy;
    r.contained = vx <= flat_slack && vy <= flat_slack;
    Consider(r, best, vx, dcx, 1.0, 0.0);
    Consider(r, best, vy, dcy, 0.0, 1.0);
    r.has_witness = !r.contained && best > 0.0;
    return r;
  }

  const double rx = og[ref * ostride];
  const double ry = og[ref * ostride + 1];
  bool flat = true;
  for (int j = 0; j < k && flat; ++j) {
    const double gx = og[j * ostride];
    const double gy = og[j * ostride + 1];
    const double cross = rx * gy - ry * gx;
    flat = cross * cross <= kFlatSine * kFlatSine * ref_n2 * (gx * gx + gy * gy);
  }

  if (flat) {
    // Outer is a segment along u: inner must lie within flat_slack of its line (normal a) and inside its ends.
    const double L = std::sqrt(ref_n2);
    const double ux = rx / L;
    const double uy = ry / L;
    const double ax = -uy;
    const double ay = ux;
    const double dn = ax * dcx + ay * dcy;
    const double vn = std::abs(dn) + SumAbsDot(ax, ay, ig, istride, m) - SumAbsDot(ax, ay, og, ostride, k);
    const double du = ux * dcx + uy * dcy;
    const double vu = std::abs(du) + SumAbsDot(ux, uy, ig, istride, m) - SumAbsDot(ux, uy, og, ostride, k);
    r.contained = vn <= flat_slack && vu <= -facet_margin;
    Consider(r, best, vn, dn, ax, ay);
    Consider(r, best, vu, du, ux, uy);
    r.has_witness = !r.contained && best > 0.0;
    return r;
  }

  for (int i = 0; i < k; ++i) {
    const double gx = og[i * ostride];
    const double gy = og[i * ostride + 1];
    const double n2 = gx * gx + gy * gy;
    if (!(n2 > 0.0)) continue;
    // Facet normal a = (−g_y, g_x), not normalised: |a| = L.
    const double ax = -gy;
    const double ay = gx;
    const double dn = ax * dcx + ay * dcy;
    // max(h_in(a) − h_out(a), h_in(−a) − h_out(−a)) = |a·Δc| + Σ|a·g_in| − Σ|a·g_out|.
    const double v = std::abs(dn) + SumAbsDot(ax, ay, ig, istride, m) - SumAbsDot(ax, ay, og, ostride, k);
    const double L = std::sqrt(n2);
    if (!(v <= -facet_margin * L)) {
      r.contained = false;
      Consider(r, best, v / L, dn, ax / L, ay / L);
      if (best > 0.0) break;  // A proof: no need to look further.
    }
  }
  r.has_witness = !r.contained && best > 0.0;
  return r;
}

}  // namespace skyshield::zonotope::internal
