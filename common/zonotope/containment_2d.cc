// The exact 2-D containment kernel: a 2-D zonotope is a polygon whose facet normals are the generators rotated
// by 90° (Althoff, Stursberg & Buss 2010, Thm. 2.1), so Z ⊆ Ω iff h_Z(a) ≤ h_Ω(a) for each of them, both signs.
// Written as plain loops over the raw columns: this runs ~100 times per shield decision.

#include <cmath>
#include <cstring>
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

// Facet counts up to this use the all-facets-at-once loop with stack arrays.
constexpr int kMaxFastFacets = 32;

// The facet test for f4 normals a_i (f4 a multiple of 4, padding normals zero, which always pass):
//   v_i = |a_i·Δc| + Σ_j |a_i·g_in,j| − Σ_j |a_i·g_out,j|  must be ≤ −margin |a_i|,
// tested without the square root: for margin ≥ 0 iff v ≤ 0 and v² ≥ margin² |a|², for margin < 0 iff v ≤ 0 or
// v² ≤ margin² |a|² (a NaN fails both). Writes v_i and returns whether every facet passes. Four facets per
// vector, two accumulators (even and odd j) to halve the add chains; built for AVX2 too where the CPU has it
// (GCC function multi-versioning), plain loops on other compilers.
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__)
typedef double Vec4 __attribute__((vector_size(32)));
typedef long long Vec4i __attribute__((vector_size(32)));

__attribute__((target_clones("avx2", "default"))) bool FacetsPass(const double* ax, const double* ay, int f4,
                                                                  const double* ig, Eigen::Index istride, int m,
                                                                  const double* og, Eigen::Index ostride, int k,
                                                                  double dcx, double dcy, double facet_margin,
                                                                  double* v_out) {
  const Vec4 zero = {0.0, 0.0, 0.0, 0.0};
  const Vec4i abs_mask = {0x7fffffffffffffffLL, 0x7fffffffffffffffLL, 0x7fffffffffffffffLL, 0x7fffffffffffffffLL};
  const double margin2 = facet_margin * facet_margin;
  Vec4i pass = {-1, -1, -1, -1};
  // |x| as a bit operation (no helper functions with vector arguments: their ABI differs between the clones).
#define SKYSHIELD_ABS4(x) reinterpret_cast<Vec4>(reinterpret_cast<Vec4i>(x) & abs_mask)
  for (int i = 0; i < f4; i += 4) {
    Vec4 a_x;
    Vec4 a_y;
    std::memcpy(&a_x, ax + i, sizeof a_x);
    std::memcpy(&a_y, ay + i, sizeof a_y);
    Vec4 even = SKYSHIELD_ABS4(a_x * dcx + a_y * dcy);
    Vec4 odd = zero;
    int j = 0;
    for (; j + 1 < m; j += 2) {
      even += SKYSHIELD_ABS4(a_x * ig[j * istride] + a_y * ig[j * istride + 1]);
      odd += SKYSHIELD_ABS4(a_x * ig[(j + 1) * istride] + a_y * ig[(j + 1) * istride + 1]);
    }
    if (j < m) even += SKYSHIELD_ABS4(a_x * ig[j * istride] + a_y * ig[j * istride + 1]);
    for (j = 0; j + 1 < k; j += 2) {
      even -= SKYSHIELD_ABS4(a_x * og[j * ostride] + a_y * og[j * ostride + 1]);
      odd -= SKYSHIELD_ABS4(a_x * og[(j + 1) * ostride] + a_y * og[(j + 1) * ostride + 1]);
    }
    if (j < k) even -= SKYSHIELD_ABS4(a_x * og[j * ostride] + a_y * og[j * ostride + 1]);
    const Vec4 v = even + odd;
    const Vec4 bound = (a_x * a_x + a_y * a_y) * margin2;
    const Vec4i ok = facet_margin >= 0.0 ? (v <= zero) & (v * v >= bound) : (v <= zero) | (v * v <= bound);
    pass &= ok;
    std::memcpy(v_out + i, &v, sizeof v);
  }
#undef SKYSHIELD_ABS4
  return pass[0] != 0 && pass[1] != 0 && pass[2] != 0 && pass[3] != 0;
}
#else
bool FacetsPass(const double* ax, const double* ay, int f4, const double* ig, Eigen::Index istride, int m,
                const double* og, Eigen::Index ostride, int k, double dcx, double dcy, double facet_margin,
                double* v_out) {
  bool pass = true;
  for (int i = 0; i < f4; ++i) {
    double v = std::abs(ax[i] * dcx + ay[i] * dcy);
    for (int j = 0; j < m; ++j) v += std::abs(ax[i] * ig[j * istride] + ay[i] * ig[j * istride + 1]);
    for (int j = 0; j < k; ++j) v -= std::abs(ax[i] * og[j * ostride] + ay[i] * og[j * ostride + 1]);
    const double bound = facet_margin * facet_margin * (ax[i] * ax[i] + ay[i] * ay[i]);
    pass &= facet_margin >= 0.0 ? (v <= 0.0) & (v * v >= bound) : (v <= 0.0) | (v * v <= bound);
    v_out[i] = v;
  }
  return pass;
}
#endif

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

  // Facet normals a = (−g_y, g_x) (not normalised) of the non-zero outer generators, and the longest generator.
  const bool fast = k <= kMaxFastFacets;
  alignas(32) double ax[kMaxFastFacets];
  alignas(32) double ay[kMaxFastFacets];
  alignas(32) double v[kMaxFastFacets];
  int f = 0;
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
    if (fast && n2 > 0.0) {
      ax[f] = -gy;
      ay[f] = gx;
      ++f;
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

  // Flat (a segment) iff Σ_j |g_ref × g_j| ≤ kFlatSine |g_ref| Σ_j |g_j|: every generator within |sin| 1e-12 of
  // g_ref on average.
  const double rx = og[ref * ostride];
  const double ry = og[ref * ostride + 1];
  double cross_sum = 0.0;
  double length_sum = 0.0;
  for (int j = 0; j < k; ++j) {
    const double gx = og[j * ostride];
    const double gy = og[j * ostride + 1];
    cross_sum += std::abs(rx * gy - ry * gx);
    length_sum += std::sqrt(gx * gx + gy * gy);
  }
  if (!(ref_n2 <= std::numeric_limits<double>::max()) || !(length_sum <= std::numeric_limits<double>::max())) {
    r.contained = false;  // Non-finite (or overflowing) outer generators: fail closed.
    return r;
  }
  const bool flat = cross_sum <= kFlatSine * std::sqrt(ref_n2) * length_sum;

  if (flat) {
    // Outer is a segment along u: inner must lie within flat_slack of its line (normal a) and inside its ends.
    const double L = std::sqrt(ref_n2);
    const double ux = rx / L;
    const double uy = ry / L;
    const double nx = -uy;
    const double ny = ux;
    const double dn = nx * dcx + ny * dcy;
    const double vn = std::abs(dn) + SumAbsDot(nx, ny, ig, istride, m) - SumAbsDot(nx, ny, og, ostride, k);
    const double du = ux * dcx + uy * dcy;
    const double vu = std::abs(du) + SumAbsDot(ux, uy, ig, istride, m) - SumAbsDot(ux, uy, og, ostride, k);
    r.contained = vn <= flat_slack && vu <= -facet_margin;
    Consider(r, best, vn, dn, nx, ny);
    Consider(r, best, vu, du, ux, uy);
    r.has_witness = !r.contained && best > 0.0;
    return r;
  }

  if (fast) {
    const int f4 = (f + 3) & ~3;
    for (int i = f; i < f4; ++i) ax[i] = ay[i] = 0.0;
    if (!FacetsPass(ax, ay, f4, ig, istride, m, og, ostride, k, dcx, dcy, facet_margin, v)) {
      r.contained = false;
      for (int i = 0; i < f; ++i) {
        const double L = std::sqrt(ax[i] * ax[i] + ay[i] * ay[i]);
        if (!(v[i] <= -facet_margin * L)) Consider(r, best, v[i] / L, ax[i] * dcx + ay[i] * dcy, ax[i] / L, ay[i] / L);
      }
    }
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
