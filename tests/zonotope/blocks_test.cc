// Block detection: products of 2-D blocks under a random permutation of the coordinates are found and decided
// exactly, in agreement with the full-dimensional halfspace test.

#include <algorithm>
#include <iostream>
#include <numeric>
#include <random>
#include <set>

#include <gtest/gtest.h>

#include "test_util.h"
#include "zonotope/containment.h"

namespace skyshield::zonotope {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

// A 6-D product of three random 2-D zonotopes, coordinates permuted by perm (block b = coords perm[2b], perm[2b+1]).
Zonotope RandomProduct(std::mt19937& rng, const std::vector<int>& perm, int generators_per_block, double c_scale,
                       double g_scale) {
  const int n = static_cast<int>(perm.size());
  VectorXd c = testing::RandomVector(rng, n, c_scale);
  MatrixXd G = MatrixXd::Zero(n, (n / 2) * generators_per_block);
  for (int b = 0; b < n / 2; ++b) {
    const MatrixXd Gb = testing::RandomMatrix(rng, 2, generators_per_block, g_scale);
    for (int j = 0; j < generators_per_block; ++j) {
      G(perm[2 * b], b * generators_per_block + j) = Gb(0, j);
      G(perm[2 * b + 1], b * generators_per_block + j) = Gb(1, j);
    }
  }
  // Shuffle the columns too.
  std::vector<int> cols(G.cols());
  std::iota(cols.begin(), cols.end(), 0);
  std::shuffle(cols.begin(), cols.end(), rng);
  MatrixXd S(n, G.cols());
  for (Eigen::Index j = 0; j < G.cols(); ++j) S.col(j) = G.col(cols[j]);
  return Zonotope(std::move(c), std::move(S));
}

TEST(DecoupledBlocksTest, FindsPermutedPairs) {
  std::mt19937 rng(8);
  for (int trial = 0; trial < 50; ++trial) {
    std::vector<int> perm = {0, 1, 2, 3, 4, 5};
    std::shuffle(perm.begin(), perm.end(), rng);
    const Zonotope a = RandomProduct(rng, perm, 3, 1.0, 1.0);
    const Zonotope b = RandomProduct(rng, perm, 2, 1.0, 1.0);
    const std::vector<std::vector<int>> blocks = DecoupledBlocks(a, b);
    ASSERT_EQ(blocks.size(), 3u);
    std::set<std::set<int>> expected;
    for (int k = 0; k < 3; ++k) expected.insert({perm[2 * k], perm[2 * k + 1]});
    std::set<std::set<int>> found;
    for (const auto& block : blocks) found.insert(std::set<int>(block.begin(), block.end()));
    EXPECT_EQ(found, expected);
  }
}

TEST(DecoupledBlocksTest, CouplingGeneratorMergesBlocksAndUntouchedCoordinatesStandAlone) {
  MatrixXd G = MatrixXd::Zero(5, 3);
  G(0, 0) = 1;
  G(1, 0) = 1;
  G(2, 1) = 1;
  G(1, 2) = 1e-3;  // Couples {0, 1} with {2}.
  G(2, 2) = 1;
  const Zonotope a(VectorXd::Zero(5), G);
  const auto blocks = DecoupledBlocks(a, Zonotope::FromPoint(VectorXd::Zero(5)));
  ASSERT_EQ(blocks.size(), 3u);
  EXPECT_EQ(blocks[0], (std::vector<int>{0, 1, 2}));
  EXPECT_EQ(blocks[1], (std::vector<int>{3}));
  EXPECT_EQ(blocks[2], (std::vector<int>{4}));
  // With tol above the coupling entry the blocks separate.
  EXPECT_EQ(DecoupledBlocks(a, a, 1e-2).size(), 4u);
}

TEST(DecoupledBlocksTest, ProductDecidedExactlyAndAgreesWithFullDimensionalHalfspace) {
  std::mt19937 rng(12);
  int contained = 0;
  int not_contained = 0;
  for (int trial = 0; trial < 300; ++trial) {
    std::vector<int> perm = {0, 1, 2, 3, 4, 5};
    std::shuffle(perm.begin(), perm.end(), rng);
    const Zonotope inner = RandomProduct(rng, perm, 1 + trial % 3, 0.25, 0.3);
    const Zonotope outer = RandomProduct(rng, perm, 2 + trial % 2, 0.1, 1.0);
    const ContainmentResult a = IsSubset(inner, outer);
    // The 6-D H-representation (C(9, 5) = 126 subsets at most) is exact too.
    const ContainmentResult h = IsSubset(inner, outer, ContainmentAlgorithm::kHalfspace);
    EXPECT_TRUE(a.exact);
    ASSERT_EQ(a.contained, h.contained) << "trial " << trial;
    // The LP may only be more cautious.
    const ContainmentResult lp = IsSubset(inner, outer, ContainmentAlgorithm::kSadraddiniTedrake);
    EXPECT_FALSE(lp.contained && !a.contained);
    if (a.contained) {
      ++contained;
      continue;
    }
    ++not_contained;
    ASSERT_TRUE(a.witness_direction.has_value());
    const VectorXd& d = *a.witness_direction;
    EXPECT_GT(inner.SupportFunction(d), outer.SupportFunction(d));
    EXPECT_GT(d.dot(*a.witness_point), outer.SupportFunction(d) - 1e-14);
    // The witness lives in one block.
    int support = 0;
    for (int i = 0; i < 6; ++i) support += d[i] != 0.0 ? 1 : 0;
    EXPECT_LE(support, 2);
  }
  EXPECT_GT(contained, 40);
  EXPECT_GT(not_contained, 40);
}

TEST(DecoupledBlocksTest, LargerBlocksUseHalfspaceAndLp) {
  // Coordinates {0, 1, 2} coupled (3-D, exact halfspace), {3, 4, 5, 6} coupled (4-D, LP), {7} alone.
  std::mt19937 rng(21);
  auto make = [&](double c_scale, double g_scale, int g3, int g4) {
    MatrixXd G = MatrixXd::Zero(8, g3 + g4 + 1);
    G.block(0, 0, 3, g3) = testing::RandomMatrix(rng, 3, g3, g_scale);
    G.block(3, g3, 4, g4) = testing::RandomMatrix(rng, 4, g4, g_scale);
    G(7, g3 + g4) = g_scale;
    return Zonotope(testing::RandomVector(rng, 8, c_scale), G);
  };
  int lp_not_shown = 0;
  for (int trial = 0; trial < 100; ++trial) {
    const Zonotope inner = make(0.1, 0.2, 3, 4);
    const Zonotope outer = make(0.05, 1.0, 5, 6);
    const ContainmentResult a = IsSubset(inner, outer);
    if (a.contained) {
      EXPECT_TRUE(a.exact);
      for (int s = 0; s < 20; ++s) {
        const VectorXd d = testing::RandomVector(rng, 8);
        EXPECT_LE(inner.SupportFunction(d), outer.SupportFunction(d));
      }
    } else if (!a.exact) {
      ++lp_not_shown;
      EXPECT_FALSE(a.witness_direction.has_value());
    } else if (a.witness_direction) {
      EXPECT_GT(inner.SupportFunction(*a.witness_direction), outer.SupportFunction(*a.witness_direction));
    }
  }
  std::cout << "[ mixed blocks ] LP could not decide " << lp_not_shown << " of 100\n";
}

}  // namespace
}  // namespace skyshield::zonotope
