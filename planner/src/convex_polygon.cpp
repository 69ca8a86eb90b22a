#include "navbench/planner/convex_polygon.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

namespace navbench::planner {
namespace {

constexpr double kPi = 3.14159265358979323846;

double cross(const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); }

}  // namespace

ConvexPolygon::ConvexPolygon(std::vector<Vec2> vertices_m) : vertices_(std::move(vertices_m)) {
  const std::size_t n = vertices_.size();
  normals_.reserve(n);
  offsets_.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2 edge = vertices_[(i + 1) % n] - vertices_[i];
    const Vec2 normal = Vec2(edge.y(), -edge.x()).normalized();
    normals_.push_back(normal);
    offsets_.push_back(normal.dot(vertices_[i]));
  }
  for (const Vec2& v : vertices_) bound_center_ += v;
  bound_center_ /= static_cast<double>(n);
  for (const Vec2& v : vertices_) {
    bound_radius_ = std::max(bound_radius_, (v - bound_center_).norm());
  }
}

ConvexPolygon ConvexPolygon::circumscribing(const Vec2& center_m, double radius_m, int sides) {
  if (sides < 3 || !(radius_m > 0.0)) {
    throw std::invalid_argument(
        "ConvexPolygon::circumscribing: need sides >= 3 and radius > 0, got " +
        std::to_string(sides) + ", " + std::to_string(radius_m));
  }
  const double step = 2.0 * kPi / sides;
  const double vertex_radius = radius_m / std::cos(step / 2.0);
  std::vector<Vec2> vertices;
  vertices.reserve(static_cast<std::size_t>(sides));
  for (int i = 0; i < sides; ++i) {
    vertices.emplace_back(center_m + vertex_radius * Vec2(std::cos(i * step), std::sin(i * step)));
  }
  return ConvexPolygon(std::move(vertices));
}

ConvexPolygon ConvexPolygon::rectangle(const Vec2& min_m, const Vec2& max_m) {
  return fromVertices({min_m, Vec2(max_m.x(), min_m.y()), max_m, Vec2(min_m.x(), max_m.y())});
}

ConvexPolygon ConvexPolygon::fromVertices(std::vector<Vec2> vertices_m) {
  const std::size_t n = vertices_m.size();
  if (n < 3) {
    throw std::invalid_argument("ConvexPolygon: need >= 3 vertices, got " + std::to_string(n));
  }
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2& a = vertices_m[i];
    const Vec2& b = vertices_m[(i + 1) % n];
    const Vec2& c = vertices_m[(i + 2) % n];
    if (!(cross(b - a, c - b) > 0.0)) {
      throw std::invalid_argument(
          "ConvexPolygon: vertices must be strictly convex and "
          "counter-clockwise; the turn at vertex " +
          std::to_string((i + 1) % n) + " is not");
    }
  }
  return ConvexPolygon(std::move(vertices_m));
}

bool ConvexPolygon::containsStrictly(const Vec2& point, double tolerance_m) const {
  for (std::size_t i = 0; i < normals_.size(); ++i) {
    if (normals_[i].dot(point) >= offsets_[i] - tolerance_m) return false;
  }
  return true;
}

bool ConvexPolygon::interiorInterval(const Vec2& a, const Vec2& b, double& u_lo, double& u_hi,
                                     double tolerance_m) const {
  // Cyrus-Beck clipping against the half-planes shrunk by the tolerance.
  const Vec2 d = b - a;
  double lo = 0.0;
  double hi = 1.0;
  for (std::size_t i = 0; i < normals_.size(); ++i) {
    const double room = offsets_[i] - tolerance_m - normals_[i].dot(a);
    const double rate = normals_[i].dot(d);
    if (std::abs(rate) < 1e-15) {
      if (room <= 0.0) return false;  // parallel and outside (or on) this edge
      continue;
    }
    const double u = room / rate;
    if (rate > 0.0) {
      hi = std::min(hi, u);
    } else {
      lo = std::max(lo, u);
    }
    if (hi <= lo) return false;
  }
  u_lo = lo;
  u_hi = hi;
  return true;
}

}  // namespace navbench::planner
