#include "polytope/h_polytope.h"

#include <cmath>
#include <random>
#include <stdexcept>

#include <gtest/gtest.h>

namespace skyshield::polytope {
namespace {

HPolytope UnitCube(int d) { return HPolytope::FromBox(Eigen::VectorXd::Zero(d), Eigen::VectorXd::Ones(d)); }

// max over the enumerated vertices of nᵀv: the support function if the enumeration is right.
double SupportOverVertices(const VertexEnumeration& ve, const Eigen::VectorXd& n) {
  return (n.transpose() * ve.vertices).maxCoeff();
}

TEST(HPolytope, FromBoxAndContains) {
  const HPolytope P = HPolytope::FromBox(Eigen::Vector2d(1.0, 2.0), Eigen::Vector2d(0.5, 0.0));
  EXPECT_EQ(P.num_rows(), 4);
  EXPECT_TRUE(P.Contains(Eigen::Vector2d(1.4, 2.0)));
  EXPECT_FALSE(P.Contains(Eigen::Vector2d(1.6, 2.0)));
  EXPECT_FALSE(P.Contains(Eigen::Vector2d(1.0, 2.1)));
  EXPECT_TRUE(P.Contains(Eigen::Vector2d(1.0, 2.1), 0.2));
}

TEST(HPolytope, ContainsZonotopeIsExact) {
  const HPolytope P = UnitCube(2);
  Eigen::Matrix2d G;
  G << 0.5, 0.5, 0.5, -0.5;  // a diamond reaching |x| + ... : support in e1 is 1.0
  EXPECT_TRUE(P.ContainsZonotope(Eigen::Vector2d::Zero(), G));
  EXPECT_FALSE(P.ContainsZonotope(Eigen::Vector2d(1e-9, 0.0), G));
  EXPECT_TRUE(P.ContainsZonotope(Eigen::Vector2d(1e-9, 0.0), G, 1e-8));
}

TEST(HPolytope, EnumeratesCubeVerticesIn1D2D3D) {
  for (int d = 1; d <= 3; ++d) {
    const VertexEnumeration ve = EnumerateVertices(UnitCube(d), 1e-12);
    ASSERT_FALSE(ve.empty);
    for (Eigen::Index v = 0; v < ve.vertices.cols(); ++v) {
      EXPECT_NEAR(ve.vertices.col(v).cwiseAbs().minCoeff(), 1.0, 1e-12) << "d = " << d;
      EXPECT_EQ(static_cast<int>(ve.incident[static_cast<size_t>(v)].size()), d);
    }
    for (const char touches : ve.row_touches) EXPECT_TRUE(touches);
  }
}

TEST(HPolytope, RedundantRowIsRemovedAndIncidencesRenumbered) {
  HPolytope P = UnitCube(3);
  P.H.conservativeResize(7, 3);
  P.h.conservativeResize(7);
  P.H.row(6) = Eigen::RowVector3d(1.0, 1.0, 1.0).normalized();
  P.h(6) = 5.0;  // far outside: touches nothing
  VertexEnumeration ve = EnumerateVertices(P, 1e-12);
  EXPECT_FALSE(ve.row_touches[6]);
  RemoveNonTouchingRows(&P, &ve);
  EXPECT_EQ(P.num_rows(), 6);
  for (const auto& rows : ve.incident) {
    for (const int r : rows) EXPECT_LT(r, 6);
  }
  // A cut through a corner stays and makes new vertices.
  P.H.conservativeResize(7, 3);
  P.h.conservativeResize(7);
  P.H.row(6) = Eigen::RowVector3d(1.0, 1.0, 1.0).normalized();
  P.h(6) = 2.0 / std::sqrt(3.0);
  ve = EnumerateVertices(P, 1e-12);
  EXPECT_TRUE(ve.row_touches[6]);
  EXPECT_NEAR(SupportOverVertices(ve, P.H.row(6).transpose()), P.h(6), 1e-12);
}

TEST(HPolytope, EmptySetHasNoVertices) {
  HPolytope P = UnitCube(2);
  P = ErodeByBox(P, Eigen::Vector2d::Zero(), Eigen::Vector2d(1.5, 0.1));
  EXPECT_TRUE(EnumerateVertices(P, 1e-12).empty);
  HPolytope Q = UnitCube(3);
  Q = ErodeByBox(Q, Eigen::Vector3d::Zero(), Eigen::Vector3d(0.1, 0.1, 1.01));
  EXPECT_TRUE(EnumerateVertices(Q, 1e-12).empty);
  HPolytope L = UnitCube(1);
  L = ErodeByBox(L, Eigen::VectorXd::Constant(1, 0.5), Eigen::VectorXd::Constant(1, 1.1));  // [0.4, −0.6]
  EXPECT_TRUE(EnumerateVertices(L, 1e-12).empty);
}

TEST(HPolytope, ErodeByBoxShiftsBySupport) {
  const HPolytope P = ErodeByBox(UnitCube(2), Eigen::Vector2d(0.1, 0.0), Eigen::Vector2d(0.2, 0.3));
  EXPECT_TRUE(P.Contains(Eigen::Vector2d(0.7, 0.7)));
  EXPECT_FALSE(P.Contains(Eigen::Vector2d(0.71, 0.0)));
  EXPECT_TRUE(P.Contains(Eigen::Vector2d(-0.9, 0.0)));
  EXPECT_FALSE(P.Contains(Eigen::Vector2d(-0.91, 0.0)));
}

// P ⊕ [−a, a] against its definition: the support function of the sum is h_P(n) + |nᵀa| in every direction,
// and h_P is read off the enumerated vertices; the computed rows must reproduce it (exactness) and every
// point v ± a of the sum must satisfy them (soundness of the row set as an outer description).
TEST(HPolytope, MinkowskiSumWithSegmentMatchesSupportFunction) {
  std::mt19937 rng(7);
  std::normal_distribution<double> normal(0.0, 1.0);
  for (int d = 1; d <= 3; ++d) {
    for (int trial = 0; trial < 30; ++trial) {
      HPolytope P = UnitCube(d);
      // A random linear image keeps it a polytope with non-trivial facets.
      Eigen::MatrixXd M = Eigen::MatrixXd::Identity(d, d);
      for (int i = 0; i < d; ++i) {
        for (int j = 0; j < d; ++j) M(i, j) += 0.4 * normal(rng);
      }
      P = PreimageUnderLinearMap(P, M);
      VertexEnumeration ve = EnumerateVertices(P, 1e-12);
      RemoveNonTouchingRows(&P, &ve);
      Eigen::VectorXd a(d);
      for (int i = 0; i < d; ++i) a(i) = normal(rng);
      const HPolytope S = MinkowskiSumSymmetricSegment(P, ve, a);
      VertexEnumeration sum_ve = EnumerateVertices(S, 1e-12);
      ASSERT_FALSE(sum_ve.empty);
      for (int probe = 0; probe < 50; ++probe) {
        Eigen::VectorXd n(d);
        for (int i = 0; i < d; ++i) n(i) = normal(rng);
        n.normalize();
        EXPECT_NEAR(SupportOverVertices(sum_ve, n), SupportOverVertices(ve, n) + std::abs(n.dot(a)), 1e-9)
            << "d = " << d << ", trial " << trial;
      }
      for (Eigen::Index v = 0; v < ve.vertices.cols(); ++v) {
        EXPECT_TRUE(S.Contains(ve.vertices.col(v) + a, 1e-9));
        EXPECT_TRUE(S.Contains(ve.vertices.col(v) - a, 1e-9));
      }
    }
  }
}

TEST(HPolytope, PreimageUnderLinearMap) {
  Eigen::Matrix2d A;
  A << 1.0, 1.0, 0.0, 1.0;
  const HPolytope P = PreimageUnderLinearMap(UnitCube(2), A);  // {x : |x1 + x2| ≤ 1, |x2| ≤ 1}
  EXPECT_TRUE(P.Contains(Eigen::Vector2d(-2.0, 1.0), 1e-12));
  EXPECT_FALSE(P.Contains(Eigen::Vector2d(-2.1, 1.0)));
  EXPECT_FALSE(P.Contains(Eigen::Vector2d(0.5, 0.6)));
  for (Eigen::Index i = 0; i < P.H.rows(); ++i) EXPECT_NEAR(P.H.row(i).norm(), 1.0, 1e-15);
}

TEST(HPolytope, Throws) {
  EXPECT_THROW(HPolytope::FromBox(Eigen::Vector2d::Zero(), Eigen::Vector3d::Ones()), std::invalid_argument);
  EXPECT_THROW(HPolytope::FromBox(Eigen::Vector4d::Zero(), Eigen::Vector4d::Ones()), std::invalid_argument);
  EXPECT_THROW(HPolytope::FromBox(Eigen::Vector2d::Zero(), Eigen::Vector2d(1.0, -1.0)), std::invalid_argument);
  EXPECT_THROW(HPolytope::FromBox(Eigen::Vector2d(NAN, 0.0), Eigen::Vector2d::Ones()), std::invalid_argument);
  const HPolytope P = UnitCube(2);
  EXPECT_THROW(P.Contains(Eigen::Vector3d::Zero()), std::invalid_argument);
  EXPECT_THROW(P.ContainsZonotope(Eigen::Vector3d::Zero(), Eigen::Matrix2d::Identity()), std::invalid_argument);
  EXPECT_THROW(P.ContainsZonotope(Eigen::Vector2d::Zero(), Eigen::Matrix3d::Identity()), std::invalid_argument);

  HPolytope no_rows;
  no_rows.H.resize(0, 2);
  no_rows.h.resize(0);
  EXPECT_THROW(EnumerateVertices(no_rows, 0.0), std::invalid_argument);
  HPolytope four_d = P;
  four_d.H = Eigen::MatrixXd::Identity(4, 4);
  four_d.h = Eigen::VectorXd::Ones(4);
  EXPECT_THROW(EnumerateVertices(four_d, 0.0), std::invalid_argument);
  HPolytope non_finite = P;
  non_finite.h(0) = INFINITY;
  EXPECT_THROW(EnumerateVertices(non_finite, 0.0), std::invalid_argument);
  EXPECT_THROW(EnumerateVertices(P, -1.0), std::invalid_argument);
  HPolytope half_plane = P;  // only x ≤ 1, y ≤ 1: unbounded
  half_plane.H = (Eigen::Matrix2d() << 1.0, 0.0, 0.0, 1.0).finished();
  half_plane.h = Eigen::Vector2d::Ones();
  EXPECT_THROW(EnumerateVertices(half_plane, 0.0), std::invalid_argument);
  HPolytope ray = UnitCube(1);
  ray.H = Eigen::MatrixXd::Ones(1, 1);
  ray.h = Eigen::VectorXd::Ones(1);
  EXPECT_THROW(EnumerateVertices(ray, 0.0), std::invalid_argument);

  HPolytope copy = P;
  VertexEnumeration ve = EnumerateVertices(UnitCube(3), 0.0);
  EXPECT_THROW(RemoveNonTouchingRows(&copy, &ve), std::invalid_argument);
  EXPECT_THROW(ErodeByBox(P, Eigen::Vector3d::Zero(), Eigen::Vector2d::Zero()), std::invalid_argument);
  EXPECT_THROW(ErodeByBox(P, Eigen::Vector2d::Zero(), Eigen::Vector3d::Zero()), std::invalid_argument);
  EXPECT_THROW(ErodeByBox(P, Eigen::Vector2d::Zero(), Eigen::Vector2d(-1.0, 0.0)), std::invalid_argument);
  const VertexEnumeration ve2 = EnumerateVertices(P, 0.0);
  EXPECT_THROW(MinkowskiSumSymmetricSegment(P, ve2, Eigen::Vector3d::Ones()), std::invalid_argument);
  EXPECT_THROW(MinkowskiSumSymmetricSegment(P, ve2, Eigen::Vector2d(NAN, 0.0)), std::invalid_argument);
  EXPECT_THROW(MinkowskiSumSymmetricSegment(P, VertexEnumeration{}, Eigen::Vector2d::Ones()), std::invalid_argument);
  EXPECT_THROW(PreimageUnderLinearMap(P, Eigen::Matrix3d::Identity()), std::invalid_argument);
  EXPECT_THROW(PreimageUnderLinearMap(P, Eigen::Matrix2d::Zero()), std::invalid_argument);
}

}  // namespace
}  // namespace skyshield::polytope
