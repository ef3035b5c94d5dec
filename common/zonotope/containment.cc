#include "zonotope/containment.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif
#include <limits>
#include <numeric>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>

#include "zonotope/containment_internal.h"
#include "zonotope/halfspace_representation.h"

namespace skyshield::zonotope {
namespace {

using internal::Check2D;
using internal::CheckHalfspaces;
using internal::Result2D;

// Coordinates up to this many are handled with bit masks and stack buffers (the shield's case).
constexpr int kMaskDimension = 64;
// Columns per set and block gathered on the stack before falling back to the heap.
constexpr int kStackColumns = 512;

void RequireTolerance(const char* what, double tol) {
  if (!(tol >= 0.0) || !std::isfinite(tol)) {
    throw std::invalid_argument(std::string(what) + ": tol must be finite and >= 0, got " + std::to_string(tol));
  }
}

// A buffer of doubles on the stack when small enough.
class ScratchBuffer {
 public:
  explicit ScratchBuffer(std::size_t size) {
    if (size > stack_.size()) {
      heap_.resize(size);
      data_ = heap_.data();
    } else {
      data_ = stack_.data();
    }
  }
  double* data() { return data_; }

 private:
  std::array<double, 2 * kStackColumns> stack_;
  std::vector<double> heap_;
  double* data_;
};

// The decision on one block, with a witness direction in the block's coordinates.
struct BlockResult {
  bool contained = true;
  bool exact = true;
  Eigen::VectorXd direction;  // Empty unless a witness (h_in(d) > h_out(d)) is known.
};

// 1-D: inner [ci ± si] ⊆ outer [co ± so] with the margin, or within tol of a point outer.
BlockResult Decide1D(double ci, double si, double co, double so, double tol) {
  BlockResult b;
  const double dc = ci - co;
  const double v = std::abs(dc) + si - so;  // max(h_in(±1) − h_out(±1)).
  b.contained = so > 0.0 ? v <= -tol : v <= tol;
  if (!b.contained && v > 0.0) b.direction = Eigen::VectorXd::Constant(1, dc >= 0.0 ? 1.0 : -1.0);
  return b;
}

BlockResult From2D(const Result2D& r) {
  BlockResult b;
  b.contained = r.contained;
  if (r.has_witness) b.direction = Eigen::Vector2d(r.dx, r.dy);
  return b;
}

BlockResult DecideHalfspace(const Eigen::VectorXd& ci, const Eigen::MatrixXd& Gi, const Zonotope& outer,
                            double tol) {
  const HalfspaceRepresentation h = ComputeHalfspaceRepresentation(outer);
  const internal::HalfspaceCheck check = CheckHalfspaces(ci, Gi, h, tol, tol);
  BlockResult b;
  b.contained = check.satisfied;
  if (!b.contained && check.largest_difference > 0.0) b.direction = check.direction;
  return b;
}

BlockResult DecideLp(const Eigen::VectorXd& ci, const Eigen::MatrixXd& Gi, const Eigen::VectorXd& co,
                     const Eigen::MatrixXd& Go, double tol) {
  BlockResult b;
  if (internal::SadraddiniTedrakeCertifies(ci, Gi, co, Go, tol)) return b;
  b.contained = false;
  const internal::DirectionSearch search = internal::SearchViolatedDirection(ci, Gi, co, Go);
  // A direction within the margin decides "not contained" as the exact tests do; a positive one is a witness.
  b.exact = search.largest_difference > -tol;
  if (search.largest_difference > 0.0) b.direction = search.direction;
  return b;
}

// Any block given by its rows: projects both sets (dropping the columns that vanish there) and decides.
BlockResult DecideProjected(const Zonotope& inner, const Zonotope& outer, const std::vector<int>& rows, double tol) {
  const int size = static_cast<int>(rows.size());
  auto project = [&](const Zonotope& z) {
    std::vector<Eigen::Index> cols;
    for (Eigen::Index j = 0; j < z.generators().cols(); ++j) {
      for (int r : rows) {
        if (z.generators()(r, j) != 0.0) {
          cols.push_back(j);
          break;
        }
      }
    }
    Eigen::VectorXd c(size);
    Eigen::MatrixXd G(size, static_cast<Eigen::Index>(cols.size()));
    for (int i = 0; i < size; ++i) {
      c[i] = z.center()[rows[i]];
      for (std::size_t j = 0; j < cols.size(); ++j) G(i, static_cast<Eigen::Index>(j)) = z.generators()(rows[i], cols[j]);
    }
    return Zonotope(std::move(c), std::move(G));
  };
  const Zonotope zi = project(inner);
  const Zonotope zo = project(outer);
  const Eigen::VectorXd& ci = zi.center();
  const Eigen::MatrixXd& Gi = zi.generators();
  const Eigen::VectorXd& co = zo.center();
  const Eigen::MatrixXd& Go = zo.generators();
  if (size == 1) return Decide1D(ci[0], Gi.cwiseAbs().sum(), co[0], Go.cwiseAbs().sum(), tol);
  if (size == 2) {
    return From2D(Check2D(ci[0], ci[1], Gi.data(), 2, static_cast<int>(Gi.cols()), co[0], co[1], Go.data(), 2,
                          static_cast<int>(Go.cols()), tol, tol));
  }
  if (size == 3) return DecideHalfspace(ci, Gi, zo, tol);
  return DecideLp(ci, Gi, co, Go, tol);
}

// inner's support point along d: c + Σ_j sign(d·g_j) g_j, without temporaries.
Eigen::VectorXd SupportPointOf(const Zonotope& inner, const Eigen::VectorXd& d) {
  Eigen::VectorXd p = inner.center();
  const Eigen::MatrixXd& G = inner.generators();
  for (Eigen::Index j = 0; j < G.cols(); ++j) {
    const double s = G.col(j).dot(d);
    if (s > 0.0) p += G.col(j);
    if (s < 0.0) p -= G.col(j);
  }
  return p;
}

ContainmentResult Finish(bool contained, bool exact, const Eigen::VectorXd* direction, const Zonotope& inner) {
  ContainmentResult result;
  result.contained = contained;
  result.exact = exact;
  if (!contained && direction != nullptr && direction->size() == inner.dimension()) {
    result.witness_point = SupportPointOf(inner, *direction);
    result.witness_direction = *direction;
  }
  return result;
}

// Lifts a block's witness direction into R^n.
Eigen::VectorXd Lift(const Eigen::VectorXd& d_block, const int* rows, int n) {
  Eigen::VectorXd d = Eigen::VectorXd::Zero(n);
  for (Eigen::Index i = 0; i < d_block.size(); ++i) d[rows[i]] = d_block[i];
  return d;
}

// Sets bit i of the words (64 per word) iff data[i] != 0 (−0 counts as zero), for i < total; the words must have
// room for total + 64 bits and are overwritten.
void NonZeroBits(const double* data, int total, std::uint64_t* words) {
  const int num_words = total / 64 + 1;
  for (int w = 0; w < num_words; ++w) {
    // Accumulated in a register: a read-modify-write of words[w] per pair would chain through memory.
    std::uint64_t word = 0;
    const int begin = 64 * w;
    const int end = std::min(total, begin + 64);
    int i = begin;
#if defined(__SSE2__)
    const __m128d zero = _mm_setzero_pd();
    for (; i + 1 < end; i += 2) {
      word |= static_cast<std::uint64_t>(_mm_movemask_pd(_mm_cmpneq_pd(_mm_loadu_pd(data + i), zero)))
              << (i - begin);
    }
#endif
    for (; i < end; ++i) word |= static_cast<std::uint64_t>(data[i] != 0.0) << (i - begin);
    words[w] = word;
  }
}

// Bits [offset, offset + n) of the bit array, n ≤ 64.
inline std::uint64_t ExtractBits(const std::uint64_t* words, int offset, int n) {
  const int word = offset >> 6;
  const int shift = offset & 63;
  std::uint64_t bits = words[word] >> shift;
  if (shift + n > 64) bits |= words[word + 1] << (64 - shift);
  return n == 64 ? bits : bits & ((std::uint64_t{1} << n) - 1);
}

// Merges a generator's row mask into the disjoint block masks.
inline void Absorb(std::uint64_t m, std::uint64_t* blocks, int& count) {
  if (m == 0) return;
  for (int i = 0; i < count; ++i) {
    if ((m & ~blocks[i]) == 0) return;  // Already inside one block.
  }
  std::uint64_t merged = m;
  int kept = 0;
  for (int i = 0; i < count; ++i) {
    if (blocks[i] & merged) {
      merged |= blocks[i];
    } else {
      blocks[kept++] = blocks[i];
    }
  }
  blocks[kept++] = merged;
  count = kept;
}

int MaskRows(std::uint64_t mask, int* rows) {
  int size = 0;
  while (mask) {
    rows[size++] = __builtin_ctzll(mask);
    mask &= mask - 1;
  }
  return size;
}

// A small array of masks on the stack when it fits.
class MaskBuffer {
 public:
  explicit MaskBuffer(std::size_t size) {
    if (size > stack_.size()) {
      heap_.resize(size);
      data_ = heap_.data();
    } else {
      data_ = stack_.data();
    }
  }
  std::uint64_t* data() { return data_; }

 private:
  std::array<std::uint64_t, 2 * kStackColumns> stack_;
  std::vector<std::uint64_t> heap_;
  std::uint64_t* data_;
};

// Above kMaskDimension coordinates: union-find blocks (DecoupledBlocks) and projected sub-problems.
ContainmentResult IsSubsetByProjectedBlocks(const Zonotope& inner, const Zonotope& outer, double tol) {
  const int n = inner.dimension();
  bool all_exact = true;
  for (const std::vector<int>& rows : DecoupledBlocks(inner, outer)) {
    const BlockResult b = DecideProjected(inner, outer, rows, tol);
    if (b.contained) continue;
    if (b.exact) {
      const Eigen::VectorXd d = b.direction.size() ? Lift(b.direction, rows.data(), n) : Eigen::VectorXd();
      return Finish(false, true, d.size() ? &d : nullptr, inner);
    }
    all_exact = false;
  }
  return Finish(all_exact, all_exact, nullptr, inner);
}

// The row mask (bit r set iff the entry in row r is non-zero) of every column of Gi, then of Go, into mask.
void ColumnRowMasks(const Eigen::MatrixXd& Gi, const Eigen::MatrixXd& Go, int n, std::uint64_t* mask) {
  const int mi = static_cast<int>(Gi.cols());
  const int mo = static_cast<int>(Go.cols());
  const int total = n * std::max(mi, mo);
  MaskBuffer words(static_cast<std::size_t>(total / 64 + 2));
  NonZeroBits(Gi.data(), n * mi, words.data());
  for (int j = 0; j < mi; ++j) mask[j] = ExtractBits(words.data(), j * n, n);
  NonZeroBits(Go.data(), n * mo, words.data());
  for (int j = 0; j < mo; ++j) mask[mi + j] = ExtractBits(words.data(), j * n, n);
}

// The finest partition of the n ≤ kMaskDimension coordinates into blocks that no column straddles, with each
// block's size and first two rows.
struct RowBlocks {
  std::array<std::uint64_t, kMaskDimension> mask;
  int count = 0;
  std::array<int, kMaskDimension> size;
  std::array<int, kMaskDimension> row0;
  std::array<int, kMaskDimension> row1;  // row0 for a 1-D block
};

RowBlocks PartitionRows(const std::uint64_t* column_mask, int columns, int n) {
  RowBlocks blocks;
  std::uint64_t previous = 0;
  for (int j = 0; j < columns; ++j) {
    if (column_mask[j] != previous) Absorb(column_mask[j], blocks.mask.data(), blocks.count);
    previous = column_mask[j];
  }
  std::uint64_t covered = 0;
  for (int b = 0; b < blocks.count; ++b) covered |= blocks.mask[b];
  for (int r = 0; r < n; ++r) {
    if (!(covered & (std::uint64_t{1} << r))) blocks.mask[blocks.count++] = std::uint64_t{1} << r;
  }
  std::array<int, kMaskDimension> rows;
  for (int b = 0; b < blocks.count; ++b) {
    blocks.size[b] = MaskRows(blocks.mask[b], rows.data());
    blocks.row0[b] = rows[0];
    blocks.row1[b] = blocks.size[b] > 1 ? rows[1] : rows[0];
  }
  return blocks;
}

// Where each 2-D block's columns start in the gathered buffers, and how many there are.
struct GatheredColumns {
  std::array<int, kMaskDimension> start_in;
  std::array<int, kMaskDimension> start_out;
  std::array<int, kMaskDimension> count_in;
  std::array<int, kMaskDimension> count_out;
};

// Gathers the columns of each 2-D block into contiguous 2 × m buffers (one pass per block, the count kept in a
// register), blocks one after the other. The buffers hold mi + 1 and mo + 1 columns.
GatheredColumns GatherTwoDimensionalBlocks(const Eigen::MatrixXd& Gi, const Eigen::MatrixXd& Go,
                                           const std::uint64_t* column_mask, const RowBlocks& blocks, int n,
                                           double* buffer_in, double* buffer_out) {
  const int mi = static_cast<int>(Gi.cols());
  const int mo = static_cast<int>(Go.cols());
  // Branch-free: every column is written at the fill position, which advances only for the block's columns
  // (the buffers hold one spare column for the last write).
  auto gather = [n](const Eigen::MatrixXd& G, const std::uint64_t* mask, int m, std::uint64_t block, int r0, int r1,
                    double* out) {
    int count = 0;
    const double* g = G.data();
    for (int j = 0; j < m; ++j, g += n) {
      out[2 * count] = g[r0];
      out[2 * count + 1] = g[r1];
      count += (mask[j] & block) != 0 ? 1 : 0;
    }
    return count;
  };
  GatheredColumns gathered;
  int filled_in = 0;
  int filled_out = 0;
  for (int b = 0; b < blocks.count; ++b) {
    if (blocks.size[b] != 2) continue;
    gathered.start_in[b] = filled_in;
    gathered.start_out[b] = filled_out;
    gathered.count_in[b] =
        gather(Gi, column_mask, mi, blocks.mask[b], blocks.row0[b], blocks.row1[b], buffer_in + 2 * filled_in);
    gathered.count_out[b] =
        gather(Go, column_mask + mi, mo, blocks.mask[b], blocks.row0[b], blocks.row1[b], buffer_out + 2 * filled_out);
    filled_in += gathered.count_in[b];
    filled_out += gathered.count_out[b];
  }
  return gathered;
}

// Pass 1: the cheap exact blocks (1-D intervals, 2-D facet normals on the gathered columns), without
// allocation. Returns the "not contained" answer of the first block that fails, or std::nullopt.
std::optional<ContainmentResult> FailingSmallBlock(const Zonotope& inner, const Zonotope& outer, const RowBlocks& blocks,
                                                   const GatheredColumns& gathered, const double* buffer_in,
                                                   const double* buffer_out, double tol) {
  const int n = inner.dimension();
  const Eigen::MatrixXd& Gi = inner.generators();
  const Eigen::MatrixXd& Go = outer.generators();
  const Eigen::VectorXd& ci = inner.center();
  const Eigen::VectorXd& co = outer.center();
  for (int b = 0; b < blocks.count; ++b) {
    if (blocks.size[b] > 2) continue;
    BlockResult result;
    const int r0 = blocks.row0[b];
    const int r1 = blocks.row1[b];
    if (blocks.size[b] == 1) {
      result = Decide1D(ci[r0], Gi.row(r0).cwiseAbs().sum(), co[r0], Go.row(r0).cwiseAbs().sum(), tol);
    } else {
      result = From2D(Check2D(ci[r0], ci[r1], buffer_in + 2 * gathered.start_in[b], 2, gathered.count_in[b], co[r0],
                              co[r1], buffer_out + 2 * gathered.start_out[b], 2, gathered.count_out[b], tol, tol));
    }
    if (!result.contained) {
      const int block_rows[2] = {r0, r1};
      const Eigen::VectorXd d = result.direction.size() ? Lift(result.direction, block_rows, n) : Eigen::VectorXd();
      return Finish(false, true, d.size() ? &d : nullptr, inner);
    }
  }
  return std::nullopt;
}

// Pass 2: the blocks above 2-D, by DecideProjected (halfspaces up to 3-D, the LP above).
ContainmentResult DecideLargeBlocks(const Zonotope& inner, const Zonotope& outer, const RowBlocks& blocks, double tol) {
  const int n = inner.dimension();
  std::array<int, kMaskDimension> rows;
  bool all_exact = true;
  for (int b = 0; b < blocks.count; ++b) {
    if (blocks.size[b] <= 2) continue;
    MaskRows(blocks.mask[b], rows.data());
    const std::vector<int> block_rows(rows.begin(), rows.begin() + blocks.size[b]);
    const BlockResult result = DecideProjected(inner, outer, block_rows, tol);
    if (result.contained) continue;
    if (result.exact) {
      const Eigen::VectorXd d = result.direction.size() ? Lift(result.direction, rows.data(), n) : Eigen::VectorXd();
      return Finish(false, true, d.size() ? &d : nullptr, inner);
    }
    all_exact = false;
  }
  return Finish(all_exact, all_exact, nullptr, inner);
}

ContainmentResult IsSubsetAuto(const Zonotope& inner, const Zonotope& outer, double tol) {
  const int n = inner.dimension();
  const Eigen::MatrixXd& Gi = inner.generators();
  const Eigen::MatrixXd& Go = outer.generators();
  const int mi = static_cast<int>(Gi.cols());
  const int mo = static_cast<int>(Go.cols());

  if (n == 2) {
    const Eigen::VectorXd& ci = inner.center();
    const Eigen::VectorXd& co = outer.center();
    const Result2D r = Check2D(ci[0], ci[1], Gi.data(), 2, mi, co[0], co[1], Go.data(), 2, mo, tol, tol);
    const BlockResult b = From2D(r);
    return Finish(b.contained, true, b.direction.size() ? &b.direction : nullptr, inner);
  }
  if (n > kMaskDimension) return IsSubsetByProjectedBlocks(inner, outer, tol);

  MaskBuffer masks(static_cast<std::size_t>(mi + mo));
  ColumnRowMasks(Gi, Go, n, masks.data());
  const RowBlocks blocks = PartitionRows(masks.data(), mi + mo, n);
  ScratchBuffer buffer_in(2 * static_cast<std::size_t>(mi + 1));
  ScratchBuffer buffer_out(2 * static_cast<std::size_t>(mo + 1));
  const GatheredColumns gathered =
      GatherTwoDimensionalBlocks(Gi, Go, masks.data(), blocks, n, buffer_in.data(), buffer_out.data());
  if (std::optional<ContainmentResult> no =
          FailingSmallBlock(inner, outer, blocks, gathered, buffer_in.data(), buffer_out.data(), tol)) {
    return std::move(*no);
  }
  return DecideLargeBlocks(inner, outer, blocks, tol);
}

}  // namespace

namespace internal {

HalfspaceCheck CheckHalfspaces(const Eigen::VectorXd& inner_center, const Eigen::MatrixXd& inner_generators,
                               const HalfspaceRepresentation& outer, double facet_margin, double flat_slack) {
  HalfspaceCheck check;
  check.largest_difference = -std::numeric_limits<double>::infinity();
  auto consider = [&](double difference, const Eigen::VectorXd& d) {
    if (difference > check.largest_difference || check.direction.size() == 0) {
      check.largest_difference = difference;
      check.direction = d;
    }
  };
  const Eigen::MatrixXd& A = outer.facet_normals;
  if (A.cols() > 0) {
    const Eigen::VectorXd h_in =
        A.transpose() * inner_center + (A.transpose() * inner_generators).cwiseAbs().rowwise().sum();
    const Eigen::VectorXd difference = h_in - outer.facet_offsets;
    for (Eigen::Index j = 0; j < difference.size(); ++j) {
      if (!(difference[j] <= -facet_margin)) check.satisfied = false;
      if (difference[j] > check.largest_difference) consider(difference[j], A.col(j));
    }
  }
  const Eigen::MatrixXd& F = outer.flat_normals;
  if (F.cols() > 0) {
    const Eigen::VectorXd offset = F.transpose() * inner_center - outer.flat_offsets;
    const Eigen::VectorXd spread = (F.transpose() * inner_generators).cwiseAbs().rowwise().sum();
    for (Eigen::Index j = 0; j < offset.size(); ++j) {
      // max(h_in(±f) − h_out(±f)) = |f·(c_in − c_out)| + Σ|f·g_in| (h_out(±f) = ±f·c_out).
      const double difference = std::abs(offset[j]) + spread[j];
      if (!(difference <= flat_slack)) check.satisfied = false;
      if (difference > check.largest_difference) {
        consider(difference, offset[j] >= 0.0 ? Eigen::VectorXd(F.col(j)) : Eigen::VectorXd(-F.col(j)));
      }
    }
  }
  return check;
}

DirectionSearch SearchViolatedDirection(const Eigen::VectorXd& cx, const Eigen::MatrixXd& Gx,
                                        const Eigen::VectorXd& cy, const Eigen::MatrixXd& Gy) {
  const Eigen::Index n = cx.size();
  Eigen::MatrixXd D(n, n + Gx.cols() + Gy.cols() + 1);
  D << Eigen::MatrixXd::Identity(n, n), Gx, Gy, cx - cy;
  DirectionSearch search;
  search.largest_difference = -std::numeric_limits<double>::infinity();
  for (Eigen::Index j = 0; j < D.cols(); ++j) {
    const double norm = D.col(j).norm();
    if (norm > 0.0) {
      D.col(j) /= norm;
    }
  }
  // max(h_x(±d) − h_y(±d)) = |d·(c_x − c_y)| + Σ|d·g_x| − Σ|d·g_y|.
  const Eigen::VectorXd offset = D.transpose() * (cx - cy);
  const Eigen::VectorXd sx = (D.transpose() * Gx).cwiseAbs().rowwise().sum();
  const Eigen::VectorXd sy = (D.transpose() * Gy).cwiseAbs().rowwise().sum();
  for (Eigen::Index j = 0; j < D.cols(); ++j) {
    if (D.col(j).squaredNorm() == 0.0) continue;
    const double difference = std::abs(offset[j]) + sx[j] - sy[j];
    if (difference > search.largest_difference) {
      search.largest_difference = difference;
      search.direction = offset[j] >= 0.0 ? Eigen::VectorXd(D.col(j)) : Eigen::VectorXd(-D.col(j));
    }
  }
  return search;
}

}  // namespace internal

ContainmentResult IsSubset(const Zonotope& inner, const Zonotope& outer, ContainmentAlgorithm algorithm,
                           double tol) {
  if (inner.dimension() != outer.dimension()) {
    throw std::invalid_argument("IsSubset: inner has dimension " + std::to_string(inner.dimension()) +
                                ", outer has dimension " + std::to_string(outer.dimension()));
  }
  RequireTolerance("IsSubset", tol);
  const int n = inner.dimension();
  switch (algorithm) {
    case ContainmentAlgorithm::kAuto:
      return IsSubsetAuto(inner, outer, tol);
    case ContainmentAlgorithm::kFacetNormals2D: {
      if (n != 2) {
        throw std::invalid_argument("IsSubset: kFacetNormals2D needs dimension 2, got " + std::to_string(n));
      }
      const Eigen::MatrixXd& Gi = inner.generators();
      const Eigen::MatrixXd& Go = outer.generators();
      const BlockResult b = From2D(Check2D(inner.center()[0], inner.center()[1], Gi.data(), 2,
                                           static_cast<int>(Gi.cols()), outer.center()[0], outer.center()[1],
                                           Go.data(), 2, static_cast<int>(Go.cols()), tol, tol));
      return Finish(b.contained, true, b.direction.size() ? &b.direction : nullptr, inner);
    }
    case ContainmentAlgorithm::kHalfspace: {
      const BlockResult b = DecideHalfspace(inner.center(), inner.generators(), outer, tol);
      return Finish(b.contained, true, b.direction.size() ? &b.direction : nullptr, inner);
    }
    case ContainmentAlgorithm::kSadraddiniTedrake: {
      const BlockResult b = DecideLp(inner.center(), inner.generators(), outer.center(), outer.generators(), tol);
      return Finish(b.contained, b.exact, b.direction.size() ? &b.direction : nullptr, inner);
    }
  }
  throw std::invalid_argument("IsSubset: unknown algorithm " + std::to_string(static_cast<int>(algorithm)));
}

ContainmentResult IsSubset2D(const Eigen::Ref<const Eigen::Vector2d>& inner_center,
                             const Eigen::Ref<const Eigen::Matrix2Xd>& inner_generators,
                             const Eigen::Ref<const Eigen::Vector2d>& outer_center,
                             const Eigen::Ref<const Eigen::Matrix2Xd>& outer_generators, double tol) {
  RequireTolerance("IsSubset2D", tol);
  ContainmentResult result;
  // Non-finite data cannot pass the kernel's comparisons (it fails closed); it is told apart only on the
  // "not contained" path, to keep the common path free of extra passes.
  const Result2D r =
      Check2D(inner_center[0], inner_center[1], inner_generators.data(), inner_generators.outerStride(),
              static_cast<int>(inner_generators.cols()), outer_center[0], outer_center[1], outer_generators.data(),
              outer_generators.outerStride(), static_cast<int>(outer_generators.cols()), tol, tol);
  if (!r.contained && (!inner_center.allFinite() || !inner_generators.allFinite() || !outer_center.allFinite() ||
                       !outer_generators.allFinite())) {
    return result;  // Not contained, not exact, no witness.
  }
  result.contained = r.contained;
  result.exact = true;
  if (r.has_witness) {
    const Eigen::Vector2d d(r.dx, r.dy);
    Eigen::Vector2d p = inner_center;
    for (Eigen::Index j = 0; j < inner_generators.cols(); ++j) {
      const double s = d.dot(inner_generators.col(j));
      if (s > 0.0) p += inner_generators.col(j);
      if (s < 0.0) p -= inner_generators.col(j);
    }
    result.witness_direction = Eigen::VectorXd(d);
    result.witness_point = Eigen::VectorXd(p);
  }
  return result;
}

bool IsSubset2DContained(const Eigen::Ref<const Eigen::Vector2d>& inner_center,
                         const Eigen::Ref<const Eigen::Matrix2Xd>& inner_generators,
                         const Eigen::Ref<const Eigen::Vector2d>& outer_center,
                         const Eigen::Ref<const Eigen::Matrix2Xd>& outer_generators, double tol) {
  RequireTolerance("IsSubset2D", tol);
  // IsSubset2D reports "contained" exactly when the kernel does (its non-finite screen only runs on a "no").
  return Check2D(inner_center[0], inner_center[1], inner_generators.data(), inner_generators.outerStride(),
                 static_cast<int>(inner_generators.cols()), outer_center[0], outer_center[1], outer_generators.data(),
                 outer_generators.outerStride(), static_cast<int>(outer_generators.cols()), tol, tol)
      .contained;
}

std::vector<std::vector<int>> DecoupledBlocks(const Zonotope& a, const Zonotope& b, double tol) {
  if (a.dimension() != b.dimension()) {
    throw std::invalid_argument("DecoupledBlocks: dimensions differ, " + std::to_string(a.dimension()) + " vs " +
                                std::to_string(b.dimension()));
  }
  RequireTolerance("DecoupledBlocks", tol);
  const int n = a.dimension();
  // Union-find over the coordinates: the non-zero rows of each generator are joined.
  std::vector<int> parent(n);
  std::iota(parent.begin(), parent.end(), 0);
  auto find = [&](int x) {
    while (parent[x] != x) {
      parent[x] = parent[parent[x]];
      x = parent[x];
    }
    return x;
  };
  for (const Zonotope* z : {&a, &b}) {
    const Eigen::MatrixXd& G = z->generators();
    for (Eigen::Index j = 0; j < G.cols(); ++j) {
      int first = -1;
      for (int r = 0; r < n; ++r) {
        if (!(std::abs(G(r, j)) > tol)) continue;
        if (first < 0) {
          first = find(r);
        } else {
          const int root = find(r);
          if (root != first) parent[root] = first;
        }
      }
    }
  }
  std::vector<std::vector<int>> blocks;
  std::vector<int> block_of_root(n, -1);
  for (int r = 0; r < n; ++r) {
    const int root = find(r);
    if (block_of_root[root] < 0) {
      block_of_root[root] = static_cast<int>(blocks.size());
      blocks.emplace_back();
    }
    blocks[block_of_root[root]].push_back(r);
  }
  return blocks;
}

bool ContainsPoint(const Zonotope& z, const Eigen::Ref<const Eigen::VectorXd>& p, double tol) {
  const int n = z.dimension();
  if (p.size() != n) {
    throw std::invalid_argument("ContainsPoint: point has size " + std::to_string(p.size()) +
                                ", zonotope has dimension " + std::to_string(n));
  }
  if (!p.allFinite()) throw std::invalid_argument("ContainsPoint: point is not finite");
  RequireTolerance("ContainsPoint", tol);
  const Eigen::VectorXd& c = z.center();
  const Eigen::MatrixXd& G = z.generators();
  if (n == 1) return std::abs(p[0] - c[0]) <= G.cwiseAbs().sum() + tol;
  if (n == 2) {
    return Check2D(p[0], p[1], nullptr, 2, 0, c[0], c[1], G.data(), 2, static_cast<int>(G.cols()), -tol, tol)
        .contained;
  }
  if (n == 3) {
    const HalfspaceRepresentation h = ComputeHalfspaceRepresentation(z);
    return CheckHalfspaces(p, Eigen::MatrixXd(3, 0), h, -tol, tol).satisfied;
  }
  return internal::PointInZonotopeLp(c, G, p, tol);
}

}  // namespace skyshield::zonotope
