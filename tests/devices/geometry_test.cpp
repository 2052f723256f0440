#include "dqlcs/devices/geometry.hpp"

#include "dqlcs/core/rng.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>
#include <limits>
#include <numbers>
#include <optional>
#include <vector>

using namespace dqlcs::devices;
using dqlcs::RngStream;

TEST_CASE("geometry: an optional real reads as std::optional<double> does, and keeps the least", "[devices]") {
  const OptionalReal none, nothing = std::nullopt, zero = 0.0, minus_zero = -0.0;
  CHECK_FALSE(none);
  CHECK_FALSE(nothing.has_value());
  CHECK(none == nothing);
  CHECK(zero.has_value());
  CHECK(zero == minus_zero); // as two optionals of 0.0 and -0.0 compare
  CHECK(none.value_or(7.5) == 7.5);
  CHECK(zero.value_or(7.5) == 0.0);
  CHECK(OptionalReal(std::numeric_limits<double>::infinity()) == none); // +inf is none: what is found is finite
  CHECK(none.optional() == std::nullopt);
  CHECK(OptionalReal(std::optional(2.5)).optional() == std::optional(2.5));
  CHECK_FALSE(OptionalReal(std::optional<double>()));
  // keep_min: the first value taken when there is none, then only a smaller one; a tie keeps the first.
  OptionalReal best;
  best.keep_min(3.0);
  CHECK(*best == 3.0);
  best.keep_min(4.0);
  CHECK(*best == 3.0);
  best.keep_min(-0.0);
  best.keep_min(0.0);
  CHECK(std::signbit(*best));
  // A NaN taken when there is none is a value, as an optional would hold it.
  OptionalReal odd;
  odd.keep_min(std::nan(""));
  CHECK(odd.has_value());
}

TEST_CASE("geometry: a disc ahead is at centre distance minus radius", "[devices]") {
  const Cone c{Vec2(0, 0), 0.0, deg(15)};
  auto d = cone_distance(c, Vec2(3, 0), 0.5);
  REQUIRE(d);
  CHECK(*d == Approx(2.5));
  CHECK(*cone_distance(c, Vec2(0.2, 0), 0.5) == 0.0); // apex inside the disc
}

TEST_CASE("geometry: a disc beside the cone is met by the cone's edge ray", "[devices]") {
  const Cone c{Vec2(0, 0), 0.0, deg(15)};
  // Centre at bearing 20°, outside the cone; radius large enough to reach the 15° edge.
  const Vec2 centre = 3.0 * Vec2(std::cos(deg(20)), std::sin(deg(20)));
  auto d = cone_distance(c, centre, 0.5);
  REQUIRE(d);
  CHECK(*d > 2.5);
  CHECK(*d < 3.0);
  CHECK_FALSE(cone_distance(c, centre, 0.1));      // too small to reach the edge
  CHECK_FALSE(cone_distance(c, Vec2(-3, 0), 0.5)); // behind
}

namespace {
/// A disc's distance inside the cone the long way: both edge rays always tried when the centre's
/// ray is outside the cone (what cone_distance did before it left clear misses untried, #32).
std::optional<double> disc_distance_every_edge(const Cone& c, const Vec2& centre, double r) {
  const Vec2 w = centre - c.apex;
  const double d = w.norm();
  if (d <= r) return 0.0;
  if (ConeSight(c).contains_direction(w)) return d - r;
  std::optional<double> best;
  for (const double edge_rad : {c.axis_rad - c.half_angle_rad, c.axis_rad + c.half_angle_rad}) {
    const Vec2 u(std::cos(edge_rad), std::sin(edge_rad));
    const double b = u.dot(w);
    const double disc = b * b - (w.squaredNorm() - r * r);
    if (disc < 0.0) continue;
    const double s = std::sqrt(disc);
    const std::optional<double> t = b - s >= 0.0 ? std::optional(b - s)
        : b + s >= 0.0                           ? std::optional(0.0)
                                                 : std::nullopt;
    if (t && (!best || *t < *best)) best = t;
  }
  return best;
}
} // namespace

TEST_CASE("geometry: a disc left without its edge rays is one neither edge ray meets, bit for bit", "[devices]") {
  // Discs all round cones of every width, many of them grazing an edge (their angular radius
  // within a hair of the gap to the cone), some nearly touching the apex, some far and tiny.
  RngStream rng(29, "edges");
  const auto u = [&](double lo, double hi) { return lo + (hi - lo) * rng.uniform01(); };
  int grazing = 0, untried = 0;
  for (int k = 0; k < 200000; ++k) {
    const Cone c{Vec2(u(-1, 1), u(-1, 1)), u(-4, 4), deg(u(0.5, 89.9))};
    const double d = k % 7 == 0 ? u(0.0, 0.02) : u(0.01, 12.0);
    const double r = k % 11 == 0 ? d * u(0.9999, 1.0001) : u(1e-4, 1.0);
    double bearing = u(-std::numbers::pi, std::numbers::pi);
    if (k % 3 == 0 && r < d) { // put the disc's rim within ±1e-5 rad of an edge
      bearing = c.half_angle_rad + std::asin(r / d) + u(-1e-5, 1e-5);
      ++grazing;
    }
    const Vec2 centre = c.apex + d * Vec2(std::cos(c.axis_rad + bearing), std::sin(c.axis_rad + bearing));
    const auto got = cone_distance(c, centre, r);
    const auto want = disc_distance_every_edge(c, centre, r);
    REQUIRE(got.has_value() == want.has_value());
    if (got) REQUIRE(std::memcmp(&*got, &*want, sizeof(double)) == 0);
    const Vec2 w = centre - c.apex;
    untried += w.norm() > r && !ConeSight(c).contains_direction(w) && ConeSight(c).clearly_misses_edges(w, w.norm(), r);
  }
  CHECK(grazing > 50000);
  CHECK(untried > 50000); // the shortcut is taken often, and never changes a bit
}

TEST_CASE("geometry: a wall across the cone is at its perpendicular distance - one beside it at the edge",
          "[devices]") {
  const Cone c{Vec2(0, 0), 0.0, deg(15)};
  CHECK(*cone_distance(c, Vec2(2, -1), Vec2(2, 1)) == Approx(2.0));
  // A wall from (2, 1) to (2, 3): only its lower end region is inside the 15° cone's upper edge.
  auto d = cone_distance(c, Vec2(2, 0.3), Vec2(2, 3));
  REQUIRE(d);
  CHECK(*d == Approx(std::hypot(2.0, 0.3)));
  CHECK_FALSE(cone_distance(c, Vec2(2, 1), Vec2(2, 3))); // entirely above 15°
}

TEST_CASE("geometry: clearance and line of sight", "[devices]") {
  WorldMap m;
  m.circles.push_back({"c", Vec2(2, 0), 0.5});
  m.walls.push_back({"w", Vec2(0, 3), Vec2(4, 3)});
  CHECK(clearance(m, Vec2(0, 0), 0.2) == Approx(1.3));
  CHECK(line_of_sight_blocked(m, Vec2(0, 0), Vec2(4, 0)));
  CHECK_FALSE(line_of_sight_blocked(m, Vec2(0, 1), Vec2(4, 1)));
  CHECK(line_of_sight_blocked(m, Vec2(1, 2), Vec2(1, 4)));
  CHECK(wrap_angle(deg(190)) == Approx(deg(-170)));
  CHECK(wrap_angle(deg(-180)) == Approx(deg(180)));
}

TEST_CASE("geometry: wrap_angle gives remainder's bits, folded into (-pi, pi]", "[devices]") {
  const auto reference = [](double a) {
    a = std::remainder(a, 2.0 * std::numbers::pi);
    return a <= -std::numbers::pi ? a + 2.0 * std::numbers::pi : a;
  };
  std::vector<double> angles{0.0,
                             -0.0,
                             std::numbers::pi,
                             -std::numbers::pi,
                             2.0 * std::numbers::pi,
                             -2.0 * std::numbers::pi,
                             3.0 * std::numbers::pi,
                             -3.0 * std::numbers::pi,
                             9.0,
                             -9.0,
                             100.0,
                             -1e6};
  for (const double a : {std::numbers::pi, 3.0 * std::numbers::pi, 9.0})
    for (const double s : {1.0, -1.0}) {
      angles.push_back(std::nextafter(s * a, 0.0));
      angles.push_back(std::nextafter(s * a, s * 100.0));
    }
  RngStream rng(1, "angles");
  for (int i = 0; i < 100000; ++i) angles.push_back(rng.uniform_real(-12.0, 12.0));
  for (const double a : angles) {
    const double w = wrap_angle(a), r = reference(a);
    INFO(a);
    CHECK(std::memcmp(&w, &r, sizeof w) == 0);
    CHECK((w > -std::numbers::pi && w <= std::numbers::pi));
  }
}

TEST_CASE("geometry: a sector never turns away a disc its cone reaches within its depth, and its box holds it",
          "[devices]") {
  std::size_t met = 0, missed = 0;
  for (int k = 0; k < 40; ++k) {
    const Sector s{Cone{Vec2(0.3 * (k % 7) - 1.0, 0.2 * (k % 5)), deg(37.0 * k), deg(3.0 + 4.0 * (k % 20))},
                   0.5 + 0.25 * (k % 9)};
    const auto [lo, hi] = s.bounds();
    for (int i = -30; i <= 30; ++i)
      for (int j = -30; j <= 30; ++j) {
        const Vec2 c = s.cone.apex + Vec2(0.1 * i, 0.1 * j);
        const double r = 0.05 + 0.01 * (((i * 7 + j * 3 + k) % 20 + 20) % 20);
        const auto d = cone_distance(s.cone, c, r);
        const bool reaches = d && *d <= s.range_m;
        if (reaches) REQUIRE(s.may_meet(c, r + 1e-9)); // a rounding of slack, as the arena adds
        met += reaches;
        missed += !s.may_meet(c, r);
        // A point of the sector lies in its box.
        if (cone_distance(s.cone, c, 0.0) && (c - s.cone.apex).norm() <= s.range_m) {
          REQUIRE(c.x() >= lo.x() - 1e-12);
          REQUIRE(c.y() >= lo.y() - 1e-12);
          REQUIRE(c.x() <= hi.x() + 1e-12);
          REQUIRE(c.y() <= hi.y() + 1e-12);
        }
      }
  }
  CHECK(met > 1000);
  CHECK(missed > 10 * met); // and it does turn most discs away
}
