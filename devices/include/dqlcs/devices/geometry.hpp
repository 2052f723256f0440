#pragma once
// The 2-D world (§5.2): beacons and obstacles. Lengths in metres, angles in radians, headings
// counter-clockwise from +x. Geometry stays in devices/: the learner never sees it.
#include <Eigen/Core>

#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace dqlcs::devices {

using Vec2 = Eigen::Vector2d;

/// A distance (m) or a time (s) a look-up may not find — no echo, no contact — read as an optional
/// but held in one double, +∞ when there is none (what is found is finite). It crosses a call in
/// one register, where a std::optional<double> crosses it through memory with its flag stored as a
/// byte and read back as a word: a load the store buffer cannot forward, a stall of some 12 cycles
/// a call (#32).
class OptionalReal {
public:
  constexpr OptionalReal() = default;
  constexpr OptionalReal(std::nullopt_t) {}               // NOLINT: reads as an optional's nullopt
  constexpr OptionalReal(double value) : value_(value) {} // NOLINT: and a value, as an optional's
  constexpr explicit OptionalReal(std::optional<double> o) : value_(o.value_or(kNone)) {}
  [[nodiscard]] constexpr bool has_value() const { return value_ != kNone; }
  constexpr explicit operator bool() const { return has_value(); }
  [[nodiscard]] constexpr const double& operator*() const { return value_; }
  [[nodiscard]] constexpr double value_or(double otherwise) const { return has_value() ? value_ : otherwise; }
  /// Keeps the smaller of this and `d` (`d` when there is none yet), as an optional's minimum would.
  constexpr void keep_min(double d) {
    if (!has_value() || d < value_) value_ = d;
  }
  [[nodiscard]] std::optional<double> optional() const { return has_value() ? std::optional(value_) : std::nullopt; }
  friend constexpr bool operator==(OptionalReal a, OptionalReal b) { return a.value_ == b.value_; }
  /// Not against a std::optional: its own operator would take "none" for unequal to nullopt.
  friend bool operator==(OptionalReal, const std::optional<double>&) = delete;

private:
  static constexpr double kNone = std::numeric_limits<double>::infinity();
  double value_ = kNone;
};

constexpr double deg(double degrees) { return degrees * std::numbers::pi / 180.0; }
constexpr double to_deg(double radians) { return radians * 180.0 / std::numbers::pi; }
/// An angle folded into (-π, π].
double wrap_angle(double a);

struct Pose {
  Vec2 position = Vec2::Zero(); ///< metres
  double heading_rad = 0.0;     ///< direction of positive translation, CCW from +x
};

/// An IR goal beacon (Fig. 5.9): seen by detectors tuned to its frequency; its housing reflects sonar.
struct Beacon {
  std::string name;
  Vec2 position = Vec2::Zero(); ///< metres
  int frequency = 2;            ///< IR frequency channel; a detector sees only its own channel
  double radius_m = 0.10;       ///< housing radius: reflects sonar, trips bumpers and the E-stop
  bool robot = false;           ///< carried by another robot of the arena (arena.hpp): named "robot <name>"
};

struct CircleObstacle {
  std::string name;
  Vec2 center = Vec2::Zero();
  double radius_m = 0.25;
  bool robot = false; ///< another robot's footprint (arena.hpp): named "robot <name>"
};

struct WallSegment {
  std::string name;
  Vec2 from = Vec2::Zero();
  Vec2 to = Vec2::Zero();
};

struct WorldMap {
  std::vector<Beacon> beacons;
  std::vector<CircleObstacle> circles;
  std::vector<WallSegment> walls;
};

/// The cosine and sine of one heading, kept while the heading keeps its bits (#32): a base
/// advanced many times along one stretch asks for the same heading's again and again. The values
/// are the very calls Motion::at and mount_pose would make, so every pose keeps its bits.
struct HeadingTrig {
  double heading_rad = 0.0;
  double cos = 1.0; ///< std::cos(heading_rad)
  double sin = 0.0; ///< std::sin(heading_rad)
  /// Whether this holds heading `h`'s, bit for bit (-0.0 is not 0.0).
  [[nodiscard]] bool holds(double h) const {
    return std::bit_cast<std::uint64_t>(h) == std::bit_cast<std::uint64_t>(heading_rad);
  }
  /// Makes this hold heading `h`'s, working them out only when it does not already.
  void of(double h) {
    if (holds(h)) return;
    *this = HeadingTrig{h, std::cos(h), std::sin(h)};
  }
};

/// A viewing cone: apex, axis direction, half of the full cone angle (< π/2).
struct Cone {
  Vec2 apex = Vec2::Zero();
  double axis_rad = 0.0;
  double half_angle_rad = 0.0;
  [[nodiscard]] bool contains_direction(const Vec2& v) const;
};

/// A cone cut at a depth: what a sensor can see (a disc about the apex when the half-angle is π).
/// An arena's neighbour structure (arena.hpp) asks it which robots a reading could involve.
struct Sector {
  Cone cone;
  double range_m = 0.0; ///< depth from the apex
  /// False only when the disc cannot meet the sector; true may be a near miss (the caller's
  /// radius carries any slack it wants).
  [[nodiscard]] bool may_meet(const Vec2& center, double radius) const;
  /// The axis-aligned box around the sector: its lower-left and upper-right corners.
  [[nodiscard]] std::pair<Vec2, Vec2> bounds() const;
};

/// Distance from the cone's apex to the nearest point of the disc that lies inside the cone.
OptionalReal cone_distance(const Cone& cone, const Vec2& center, double radius);
/// Distance from the cone's apex to the nearest point of the segment that lies inside the cone.
OptionalReal cone_distance(const Cone& cone, const Vec2& a, const Vec2& b);

/// A cone's two edge rays kept from one reading to the next (#32): valid while the cone's axis
/// angle, and so the rays' very calls, repeat bit for bit (a sensor whose robot did not turn).
struct KeptEdges {
  std::uint64_t axis_bits = 0; ///< std::bit_cast of the axis angle the rays were worked out for
  bool known = false;
  std::array<Vec2, 2> rays{Vec2::Zero(), Vec2::Zero()};
};

/// A cone's trigonometry worked out once for all the objects it is asked about (#32): the axis's
/// unit vector and the half-angle's cosine, the two edge rays when first needed. Each value is the
/// very call Cone would make, with the same argument, so every result keeps its bits.
class ConeSight {
public:
  explicit ConeSight(const Cone& c)
      : ConeSight(c, Vec2(std::cos(c.axis_rad), std::sin(c.axis_rad)), std::cos(c.half_angle_rad)) {}
  /// With `axis` = (cos, sin) of c.axis_rad and `cos_half` = cos(c.half_angle_rad) already at hand,
  /// from cones that share them (asserted in debug builds). With `kept`, edge rays worked out for
  /// the same axis angle before are reused, and new ones kept there (its half-angle must not change).
  ConeSight(const Cone& c, const Vec2& axis, double cos_half, KeptEdges* kept = nullptr);
  ConeSight(const ConeSight&) = delete; // it may point into itself
  ConeSight& operator=(const ConeSight&) = delete;
  [[nodiscard]] const Vec2& apex() const { return cone_.apex; }
  [[nodiscard]] bool contains_direction(const Vec2& v) const {
    const double n = v.norm();
    if (n == 0.0) return true;
    return axis_.dot(v) >= n * cos_half_;
  }
  /// The edge rays' unit vectors: at axis - half (index 0) and axis + half (index 1).
  [[nodiscard]] const std::array<Vec2, 2>& edges() const;
  /// True only when neither edge ray can meet the disc of radius r whose centre lies at w from the
  /// apex, |w| = d > r, outside the cone: the disc is farther round from the axis than the cone's
  /// half-angle plus the disc's own angular radius asin(r/d), by a margin far above rounding.
  /// False may still be a miss (the edge rays then say so).
  [[nodiscard]] bool clearly_misses_edges(const Vec2& w, double d, double r) const;

private:
  Cone cone_;
  Vec2 axis_;
  double cos_half_;
  mutable KeptEdges own_; ///< mutable: edges() fills it in on a const sight
  KeptEdges* edges_;      ///< &own_, or the caller's
};

/// Nearest reflecting surface inside the cone over every object of the map, if it lies within
/// `within_m` of the apex (objects farther than that are not worked out).
OptionalReal nearest_in_cone(const WorldMap& map, const ConeSight& cone,
                             double within_m = std::numeric_limits<double>::infinity());
inline OptionalReal nearest_in_cone(const WorldMap& map, const Cone& cone,
                                    double within_m = std::numeric_limits<double>::infinity()) {
  return nearest_in_cone(map, ConeSight(cone), within_m);
}

double distance_to_segment(const Vec2& p, const Vec2& a, const Vec2& b);
/// Smallest gap between a disc (the robot's footprint) and any object of the map (negative: overlap).
double clearance(const WorldMap& map, const Vec2& center, double radius);
/// The object nearest the disc: an index over the map's beacons, then circles, then walls.
std::size_t nearest_object(const WorldMap& map, const Vec2& center, double radius);
/// The point of object `object` (nearest_object's index) nearest to `p`.
Vec2 nearest_point(const WorldMap& map, std::size_t object, const Vec2& p);
/// "beacon goal", "obstacle post", "wall north", "robot b": what nearest_object's index names.
std::string object_name(const WorldMap& map, std::size_t object);
/// True when a circle obstacle or a wall cuts the straight line from `from` to `to`.
bool line_of_sight_blocked(const WorldMap& map, const Vec2& from, const Vec2& to);

} // namespace dqlcs::devices
