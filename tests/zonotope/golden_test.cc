// Comparison with an independent implementation: answers computed by scipy (Qhull hulls of the vertex images,
// HiGHS LPs) with tests/golden/zonotope/make_golden.py.

#include <fstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "zonotope/containment.h"
#include "zonotope/disjointness.h"

namespace skyshield::zonotope {
namespace {

nlohmann::json Load(const std::string& name) {
  std::ifstream in(std::string(SKYSHIELD_ZONOTOPE_GOLDEN_DIR) + "/" + name);
  EXPECT_TRUE(in.good()) << "missing golden file " << name;
  return nlohmann::json::parse(in);
}

Eigen::VectorXd Vector(const nlohmann::json& j) {
  Eigen::VectorXd v(static_cast<Eigen::Index>(j.size()));
  for (std::size_t i = 0; i < j.size(); ++i) v[static_cast<Eigen::Index>(i)] = j[i].get<double>();
  return v;
}

// Generators stored as a list of columns.
Eigen::MatrixXd Columns(const nlohmann::json& j, Eigen::Index rows) {
  Eigen::MatrixXd G(rows, static_cast<Eigen::Index>(j.size()));
  for (std::size_t c = 0; c < j.size(); ++c) G.col(static_cast<Eigen::Index>(c)) = Vector(j[c]);
  return G;
}

TEST(GoldenTest, ContainmentMatchesQhull) {
  const nlohmann::json data = Load("containment_cases.json");
  for (const char* key : {"2d", "3d"}) {
    int count = 0;
    for (const nlohmann::json& c : data[key]) {
      const Eigen::VectorXd ci = Vector(c["inner_center"]);
      const Eigen::VectorXd co = Vector(c["outer_center"]);
      const Zonotope inner(ci, Columns(c["inner_generators"], ci.size()));
      const Zonotope outer(co, Columns(c["outer_generators"], co.size()));
      const bool expected = c["contained"].get<bool>();
      EXPECT_EQ(IsSubset(inner, outer).contained, expected) << key << " case " << count;
      EXPECT_EQ(IsSubset(inner, outer, ContainmentAlgorithm::kHalfspace).contained, expected) << key << " " << count;
      // The LP is sufficient: it may miss a containment, never invent one.
      const ContainmentResult lp = IsSubset(inner, outer, ContainmentAlgorithm::kSadraddiniTedrake);
      if (!expected) {
        EXPECT_FALSE(lp.contained) << key << " case " << count;
      }
      ++count;
    }
    EXPECT_GT(count, 100);
  }
}

TEST(GoldenTest, DisjointnessMatchesHighs) {
  const nlohmann::json data = Load("disjointness_cases.json");
  int count = 0;
  for (const nlohmann::json& c : data["cases"]) {
    const Eigen::VectorXd center = Vector(c["center"]);
    const Zonotope z(center, Columns(c["generators"], 3));
    std::vector<Eigen::Vector2d> polygon;
    for (const nlohmann::json& v : c["polygon"]) polygon.emplace_back(v[0].get<double>(), v[1].get<double>());
    const ConvexPrism prism(polygon, c["z_min"].get<double>(), c["z_max"].get<double>());
    const bool expected = c["disjoint"].get<bool>();
    EXPECT_EQ(AreDisjoint(z, prism).disjoint, expected) << "case " << count;
    EXPECT_EQ(FindCommonPoint(z, prism).has_value(), !expected) << "case " << count;
    ++count;
  }
  EXPECT_GT(count, 200);
}

}  // namespace
}  // namespace skyshield::zonotope
