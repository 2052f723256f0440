#include "dqlcs/devices/geometry.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <cassert>
#include <cmath>
#include <limits>

namespace dqlcs::devices {
namespace {
Vec2 unit(double angle) { return Vec2(std::cos(angle), std::sin(angle)); }
double cross(const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); }

/// First t >= 0 where apex + t·u meets the circle, if any.
OptionalReal ray_circle(const Vec2& apex, const Vec2& u, const Vec2& c, double r) {
  const Vec2 w = c - apex;
  const double b = u.dot(w);
  const double disc = b * b - (w.squaredNorm() - r * r);
  if (disc < 0.0) return std::nullopt;
  const double s = std::sqrt(disc);
  if (b - s >= 0.0) return b - s;
  if (b + s >= 0.0) return 0.0; // apex inside the circle
  return std::nullopt;
}

/// t >= 0 where apex + t·u crosses the segment a-b, if any.
OptionalReal ray_segment(const Vec2& apex, const Vec2& u, const Vec2& a, const Vec2& b) {
  const Vec2 e = b - a;
  const double denom = cross(u, e);
  if (denom == 0.0) return std::nullopt;
  const Vec2 w = a - apex;
  const double t = cross(w, e) / denom;
  const double s = cross(w, u) / denom;
  if (t < 0.0 || s < 0.0 || s > 1.0) return std::nullopt;
  return t;
}
} // namespace

double wrap_angle(double a) {
  // remainder(a, 2π) is exact: a itself on [-π, π], and a ∓ 2π for π < |a| < 9 (< 3π), where
  // the subtraction is exact too (Sterbenz). So these two cheap forms give remainder's bits.
  constexpr double pi = std::numbers::pi;
  if (a > -pi && a <= pi) return a;
  // An exact zero keeps a's sign, as remainder's does (at a = ±2π).
  if (a > pi && a < 9.0) return a - 2.0 * pi;
  if (a <= -pi && a > -9.0) return a == -2.0 * pi ? -0.0 : a + 2.0 * pi; // -π: remainder's -π, folded to π
  a = std::remainder(a, 2.0 * pi);
  return a <= -std::numbers::pi ? a + 2.0 * std::numbers::pi : a;
}

ConeSight::ConeSight(const Cone& c, const Vec2& axis, double cos_half, KeptEdges* kept)
    : cone_(c), axis_(axis), cos_half_(cos_half), edges_(kept != nullptr ? kept : &own_) {
  assert(axis == unit(c.axis_rad) && cos_half == std::cos(c.half_angle_rad) && "the very calls' values");
}

const std::array<Vec2, 2>& ConeSight::edges() const {
  const auto bits = std::bit_cast<std::uint64_t>(cone_.axis_rad);
  if (!edges_->known || edges_->axis_bits != bits) {
    edges_->rays = {unit(cone_.axis_rad - cone_.half_angle_rad), unit(cone_.axis_rad + cone_.half_angle_rad)};
    edges_->axis_bits = bits;
    edges_->known = true;
  }
  assert(edges_->rays[0] == unit(cone_.axis_rad - cone_.half_angle_rad) && "a kept ray is the very call's value");
  return edges_->rays;
}

bool ConeSight::clearly_misses_edges(const Vec2& w, double d, double r) const {
  // θ (w from the axis) > half + α, α = asin(r/d), in cosines: cos θ < cos half cos α − sin half sin α.
  // The margins: 1e-6 in the cosine (an angle of at least 1e-6 rad) and d at least r(1 + 1e-6),
  // against rounding of some 1e-16 in each; then each edge's ray_circle finds no root, or only
  // one behind the apex (#32).
  constexpr double kCosineMargin = 1e-6;
  if (d <= r * (1.0 + 1e-6) || cone_.half_angle_rad >= std::numbers::pi / 2.0) return false;
  const double sin_alpha = r / d;
  const double cos_alpha = std::sqrt(1.0 - sin_alpha * sin_alpha);
  const double sin_half = std::sqrt(std::max(0.0, 1.0 - cos_half_ * cos_half_));
  return axis_.dot(w) / d < cos_half_ * cos_alpha - sin_half * sin_alpha - kCosineMargin;
}

namespace {
/// A bound's margin: an edge ray's hit, rounded, may come out a few ulps (1e-14 m at 10 m) under the
/// object's distance from the apex, and must still be tried. 1 nm is far above that.
constexpr double kBoundSlack_m = 1e-9;

/// A disc's distance inside the cone, when it could be at most `bound` (its distance from the apex
/// is a lower bound: a disc farther than `bound` is left, with its trigonometry, untried).
OptionalReal disc_distance(const ConeSight& cone, const Vec2& center, double radius,
                           double bound = std::numeric_limits<double>::infinity()) {
  const Vec2 w = center - cone.apex();
  const double d = w.norm();
  if (d <= radius) return 0.0;
  if (d - radius > bound + kBoundSlack_m) return std::nullopt;
  // The disc's nearest point lies on the ray to its centre: if that ray is inside the cone, done;
  // otherwise the nearest point of disc ∩ cone lies on one of the cone's edge rays (convexity).
  if (cone.contains_direction(w)) return d - radius;
  if (cone.clearly_misses_edges(w, d, radius)) return std::nullopt; // without the edges' trigonometry
  OptionalReal best;
  for (const Vec2& edge : cone.edges())
    if (auto t = ray_circle(cone.apex(), edge, center, radius)) best.keep_min(*t);
  return best;
}

/// A segment's distance inside the cone, when it could be at most `bound` (as disc_distance's).
OptionalReal segment_distance(const ConeSight& cone, const Vec2& a, const Vec2& b,
                              double bound = std::numeric_limits<double>::infinity()) {
  const Vec2& apex = cone.apex();
  const Vec2 e = b - a;
  const double len2 = e.squaredNorm();
  const double s = len2 == 0.0 ? 0.0 : std::clamp((apex - a).dot(e) / len2, 0.0, 1.0);
  const Vec2 foot = a + s * e; // the segment's point nearest the apex
  const double foot_distance = (foot - apex).norm();
  if (foot_distance > bound + kBoundSlack_m) return std::nullopt;
  if (cone.contains_direction(foot - apex)) return foot_distance;
  // Otherwise the nearest point of (segment ∩ cone) is an end of that sub-segment.
  OptionalReal best;
  for (const Vec2* p : {&a, &b})
    if (cone.contains_direction(*p - apex)) best.keep_min((*p - apex).norm());
  for (const Vec2& edge : cone.edges())
    if (auto t = ray_segment(apex, edge, a, b)) best.keep_min(*t);
  return best;
}
} // namespace

bool Cone::contains_direction(const Vec2& v) const { return ConeSight(*this).contains_direction(v); }

bool Sector::may_meet(const Vec2& center, double radius) const {
  const Vec2 w = center - cone.apex;
  const double d = w.norm();
  if (d <= radius) return true;
  if (d - radius > range_m) return false;
  // Inside the cone, the ray to the centre reaches the disc within the depth; outside it, the
  // sector's point nearest the centre lies on an edge.
  const ConeSight sight(cone);
  if (sight.contains_direction(w)) return true;
  for (const Vec2& edge : sight.edges())
    if (distance_to_segment(center, cone.apex, cone.apex + range_m * edge) <= radius) return true;
  return false;
}

std::pair<Vec2, Vec2> Sector::bounds() const {
  Vec2 lo = cone.apex, hi = cone.apex;
  const auto take = [&](const Vec2& p) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  };
  const ConeSight sight(cone);
  for (const Vec2& edge : sight.edges()) take(cone.apex + range_m * edge);
  // The arc's extremes along the axes, where the cone holds them.
  for (const Vec2& u : {Vec2(1, 0), Vec2(0, 1), Vec2(-1, 0), Vec2(0, -1)})
    if (sight.contains_direction(u)) take(cone.apex + range_m * u);
  return {lo, hi};
}

OptionalReal cone_distance(const Cone& cone, const Vec2& center, double radius) {
  return disc_distance(ConeSight(cone), center, radius);
}

OptionalReal cone_distance(const Cone& cone, const Vec2& a, const Vec2& b) {
  return segment_distance(ConeSight(cone), a, b);
}

OptionalReal nearest_in_cone(const WorldMap& map, const ConeSight& sight, double within_m) {
  OptionalReal best;
  // An object can win only if it might lie nearer than the best so far (and within within_m).
  const auto bound = [&] { return best ? std::min(*best, within_m) : within_m; };
  const auto take = [&](OptionalReal d) {
    if (d && *d <= within_m) best.keep_min(*d);
  };
  for (const auto& b : map.beacons) take(disc_distance(sight, b.position, b.radius_m, bound()));
  for (const auto& c : map.circles) take(disc_distance(sight, c.center, c.radius_m, bound()));
  for (const auto& w : map.walls) take(segment_distance(sight, w.from, w.to, bound()));
  return best;
}

double distance_to_segment(const Vec2& p, const Vec2& a, const Vec2& b) {
  const Vec2 e = b - a;
  const double len2 = e.squaredNorm();
  const double s = len2 == 0.0 ? 0.0 : std::clamp((p - a).dot(e) / len2, 0.0, 1.0);
  return (p - (a + s * e)).norm();
}

double clearance(const WorldMap& map, const Vec2& center, double radius) {
  double best = std::numeric_limits<double>::infinity();
  for (const auto& b : map.beacons) best = std::min(best, (b.position - center).norm() - b.radius_m - radius);
  for (const auto& c : map.circles) best = std::min(best, (c.center - center).norm() - c.radius_m - radius);
  for (const auto& w : map.walls) best = std::min(best, distance_to_segment(center, w.from, w.to) - radius);
  return best;
}

std::size_t nearest_object(const WorldMap& map, const Vec2& center, double radius) {
  std::size_t best = 0;
  double gap = std::numeric_limits<double>::infinity();
  std::size_t i = 0;
  auto consider = [&](double g) {
    if (g < gap) {
      gap = g;
      best = i;
    }
    ++i;
  };
  for (const auto& b : map.beacons) consider((b.position - center).norm() - b.radius_m - radius);
  for (const auto& c : map.circles) consider((c.center - center).norm() - c.radius_m - radius);
  for (const auto& w : map.walls) consider(distance_to_segment(center, w.from, w.to) - radius);
  return best;
}

Vec2 nearest_point(const WorldMap& map, std::size_t object, const Vec2& p) {
  auto on_circle = [&](const Vec2& c, double r) {
    const Vec2 d = p - c;
    const double n = d.norm();
    return n == 0.0 ? c : Vec2(c + d * (r / n));
  };
  if (object < map.beacons.size()) return on_circle(map.beacons[object].position, map.beacons[object].radius_m);
  object -= map.beacons.size();
  if (object < map.circles.size()) return on_circle(map.circles[object].center, map.circles[object].radius_m);
  object -= map.circles.size();
  if (object >= map.walls.size()) return p;
  const WallSegment& w = map.walls[object];
  const Vec2 e = w.to - w.from;
  const double len2 = e.squaredNorm();
  const double t = len2 == 0.0 ? 0.0 : std::clamp((p - w.from).dot(e) / len2, 0.0, 1.0);
  return w.from + t * e;
}

std::string object_name(const WorldMap& map, std::size_t object) {
  if (object < map.beacons.size()) return (map.beacons[object].robot ? "robot " : "beacon ") + map.beacons[object].name;
  object -= map.beacons.size();
  if (object < map.circles.size())
    return (map.circles[object].robot ? "robot " : "obstacle ") + map.circles[object].name;
  object -= map.circles.size();
  if (object < map.walls.size()) return "wall " + map.walls[object].name;
  return "";
}

bool line_of_sight_blocked(const WorldMap& map, const Vec2& from, const Vec2& to) {
  for (const auto& c : map.circles)
    if (distance_to_segment(c.center, from, to) < c.radius_m) return true;
  const Vec2 d = to - from;
  for (const auto& w : map.walls) {
    const Vec2 e = w.to - w.from;
    const double denom = cross(d, e);
    if (denom == 0.0) continue;
    const Vec2 q = w.from - from;
    const double t = cross(q, e) / denom;
    const double s = cross(q, d) / denom;
    if (t > 0.0 && t < 1.0 && s >= 0.0 && s <= 1.0) return true;
  }
  return false;
}

} // namespace dqlcs::devices
