#pragma once
// Convex polygons for the visibility graph.

#include <vector>

#include "navbench/common/types.hpp"

namespace navbench::planner {

/// A convex polygon with counter-clockwise vertices. Construct through the factories, which
/// also precompute the outward edge normals and a bounding circle.
class ConvexPolygon {
 public:
  /// The regular N-gon whose edges are tangent to the circle (it contains the circle).
  /// Throws std::invalid_argument unless sides >= 3 and radius_m > 0.
  static ConvexPolygon circumscribing(const Vec2& center_m, double radius_m, int sides);
  static ConvexPolygon rectangle(const Vec2& min_m, const Vec2& max_m);
  /// Vertices must be convex and counter-clockwise; throws std::invalid_argument otherwise.
  static ConvexPolygon fromVertices(std::vector<Vec2> vertices_m);

  const std::vector<Vec2>& vertices() const { return vertices_; }
  std::size_t size() const { return vertices_.size(); }
  const Vec2& vertex(std::size_t i) const { return vertices_[i % vertices_.size()]; }

  /// True when `point` is strictly inside, by more than `tolerance_m`; points on the
  /// boundary are outside, so paths may touch polygons.
  bool containsStrictly(const Vec2& point, double tolerance_m = 1e-9) const;

  /// The open parameter interval (u_lo, u_hi) within [0, 1] where a + u (b - a) is strictly
  /// inside; returns false when the segment only touches or misses the polygon.
  bool interiorInterval(const Vec2& a, const Vec2& b, double& u_lo, double& u_hi,
                        double tolerance_m = 1e-9) const;
  bool segmentCrossesInterior(const Vec2& a, const Vec2& b, double tolerance_m = 1e-9) const {
    double lo = 0.0;
    double hi = 0.0;
    return interiorInterval(a, b, lo, hi, tolerance_m);
  }

  const Vec2& boundingCenter() const { return bound_center_; }
  double boundingRadius() const { return bound_radius_; }

 private:
  explicit ConvexPolygon(std::vector<Vec2> vertices_m);

  std::vector<Vec2> vertices_;
  std::vector<Vec2> normals_;    // outward unit normal of edge i -> i+1
  std::vector<double> offsets_;  // normals_[i].dot(x) <= offsets_[i] inside
  Vec2 bound_center_ = Vec2::Zero();
  double bound_radius_ = 0.0;
};

}  // namespace navbench::planner
