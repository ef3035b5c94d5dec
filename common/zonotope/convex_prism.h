#pragma once

#include <vector>

#include <Eigen/Dense>

namespace skyshield::zonotope {

/// A convex prism P = {p ∈ R^3 : (p_x, p_y) ∈ conv(polygon_xy), z_min ≤ p_z ≤ z_max}: a strictly convex polygon in
/// the xy-plane extruded vertically. The obstacles of the paper (Sec. V, the canyon walls) are such prisms.
///
/// The vertices are stored counter-clockwise; edge k runs from vertex k to vertex k+1 (mod V), its outward unit
/// normal is a_k and P's side faces are a_k·(x, y) ≤ b_k.
class ConvexPrism {
 public:
  /// @param polygon_xy vertices in either orientation, at least 3, no repeated or collinear consecutive vertices.
  /// @param z_min_m floor of the prism [m].
  /// @param z_max_m ceiling of the prism [m].
  /// @throws std::invalid_argument if there are fewer than 3 vertices.
  /// @throws std::invalid_argument if a vertex or a height is not finite.
  /// @throws std::invalid_argument if the polygon is not strictly convex (repeated or collinear consecutive
  ///         vertices, turns of both signs), is self-intersecting (winds more than once) or has zero area.
  /// @throws std::invalid_argument if z_min_m >= z_max_m.
  ConvexPrism(std::vector<Eigen::Vector2d> polygon_xy, double z_min_m, double z_max_m);

  /// The vertices, counter-clockwise.
  const std::vector<Eigen::Vector2d>& vertices() const { return vertices_; }
  double z_min_m() const { return z_min_m_; }
  double z_max_m() const { return z_max_m_; }
  /// Outward unit normals a_k of the edges (edge k from vertex k to k+1).
  const std::vector<Eigen::Vector2d>& edge_normals() const { return edge_normals_; }
  /// Offsets b_k = a_k·v_k of the side faces.
  const std::vector<double>& edge_offsets() const { return edge_offsets_; }

  /// True iff p ∈ P (the closed prism), evaluated with the exact edge cross products, no normalisation.
  /// False for a non-finite p.
  bool Contains(const Eigen::Vector3d& p) const;

  /// The support function h_P(d) = max_k d_xy·v_k + max(d_z z_min, d_z z_max).
  double SupportFunction(const Eigen::Vector3d& d) const;

 private:
  std::vector<Eigen::Vector2d> vertices_;
  std::vector<Eigen::Vector2d> edge_normals_;
  std::vector<double> edge_offsets_;
  double z_min_m_;
  double z_max_m_;
};

}  // namespace skyshield::zonotope
