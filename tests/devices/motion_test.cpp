#include "dqlcs/devices/motion.hpp"

#include "dqlcs/core/rng.hpp"

#include <catch2/catch.hpp>

#include <bit>
#include <cmath>
#include <cstdint>

using namespace dqlcs;
using namespace dqlcs::devices;

TEST_CASE("motion: an arc at constant velocities returns to its start after one turn", "[devices]") {
  const Motion m{Pose{Vec2(1, 2), 0.3}, 0.2, 0.5};
  const double period = 2.0 * std::numbers::pi / 0.5;
  CHECK((m.at(period).position - m.start.position).norm() < 1e-12);
  CHECK((m.at(period / 2).position - m.start.position).norm() == Approx(2 * 0.2 / 0.5)); // the diameter
}

TEST_CASE("motion: driving straight at a wall touches it when the gap closes", "[devices]") {
  WorldMap map;
  map.walls.push_back({"wall", Vec2(2, -1), Vec2(2, 1)});
  const Motion m{Pose{Vec2(0, 0), 0.0}, 0.25, 0.0};
  const auto t = first_contact(map, m, 0.2, 0.05);
  REQUIRE(t);
  CHECK(*t == Approx((2.0 - 0.2 - 0.05) / 0.25));
  CHECK_FALSE(first_contact(map, Motion{Pose{Vec2(0, 0), std::numbers::pi}, 0.25, 0.0}, 0.2, 0.05)); // away from it
  CHECK_FALSE(first_contact(map, Motion{Pose{Vec2(0, 0), 0.0}, 0.0, 1.0}, 0.2, 0.05));               // turning in place
  CHECK(*first_contact(map, Motion{Pose{Vec2(1.8, 0), 0.0}, 0.0, 0.0}, 0.2, 0.05) == 0.0);           // already there
}

TEST_CASE("motion: the analytic time of first contact agrees with a fine numerical search on random geometry",
          "[devices]") {
  RngStream rng(2026, "motion-test");
  const double radius = 0.2, gap = 0.05, horizon = 40.0, dt = 1e-3;
  int hits = 0, arc_hits = 0, misses = 0, grazes = 0;
  for (int k = 0; k < 150; ++k) {
    WorldMap map;
    auto point = [&] { return Vec2(rng.uniform_real(-4, 4), rng.uniform_real(-4, 4)); };
    for (int i = 0; i < 3; ++i) map.walls.push_back({"w", point(), point()});
    for (int i = 0; i < 2; ++i) map.circles.push_back({"c", point(), rng.uniform_real(0.05, 0.6)});
    map.beacons.push_back({"b", point(), 2, 0.1});
    Pose start{point(), rng.uniform_real(-3.1, 3.1)};
    if (clearance(map, start.position, radius) <= gap) continue; // starts in contact: trivially 0
    const double v = rng.uniform_real(-0.4, 0.4);
    const double w = k % 4 == 0 ? 0.0 : rng.uniform_real(-0.6, 0.6);
    const Motion m{start, v, w};
    const auto analytic = first_contact(map, m, radius, gap);
    // The start heading's trigonometry handed in gives the very same bits; another heading's is
    // not taken for it.
    HeadingTrig trig;
    trig.of(start.heading_rad);
    HeadingTrig other;
    other.of(start.heading_rad + 0.5);
    for (const HeadingTrig* t : {&trig, &other}) {
      const auto handed = first_contact(map, m, radius, gap, t);
      REQUIRE(handed.has_value() == analytic.has_value());
      if (analytic) CHECK(std::bit_cast<std::uint64_t>(*handed) == std::bit_cast<std::uint64_t>(*analytic));
    }
    auto inside = [&](double t) { return clearance(map, m.at(t).position, radius) <= gap; };
    // The first sample in contact, then bisection to the crossing.
    std::optional<double> numeric;
    for (double t = dt; t <= horizon; t += dt)
      if (inside(t)) {
        double lo = t - dt, hi = t;
        for (int i = 0; i < 60; ++i) (inside((lo + hi) / 2) ? hi : lo) = (lo + hi) / 2;
        numeric = hi;
        break;
      }
    INFO("case " << k << ": v " << v << " w " << w);
    if (numeric) {
      REQUIRE(analytic);
      CHECK(std::abs(*analytic - *numeric) < 1e-6);
      ++hits;
      arc_hits += w != 0.0;
    } else if (analytic && *analytic < horizon - dt) {
      // Contact the samples stepped over: a graze. It must really touch, and only just.
      CHECK(clearance(map, m.at(*analytic).position, radius) == Approx(gap).margin(1e-9));
      ++grazes;
    } else {
      ++misses;
    }
    if (analytic && *analytic > 0.0 && *analytic < horizon)
      CHECK(clearance(map, m.at(*analytic).position, radius) == Approx(gap).margin(1e-9));
  }
  CHECK(hits > 40);
  CHECK(arc_hits > 20);
  CHECK(misses > 10);
  CHECK(grazes <= 3);
}

namespace {
/// Motion::at as it was before the heading's trigonometry was kept (#32): every call afresh.
Pose at_afresh(const Motion& m, double t) {
  Pose p = m.start;
  if (t == 0.0) return p;
  const double th = m.start.heading_rad;
  if (m.w_radps == 0.0) {
    p.position += m.v_mps * t * Vec2(std::cos(th), std::sin(th));
  } else {
    const double th1 = th + m.w_radps * t;
    p.position += (m.v_mps / m.w_radps) * Vec2(std::sin(th1) - std::sin(th), std::cos(th) - std::cos(th1));
    p.heading_rad = wrap_angle(th1);
  }
  return p;
}
bool same_bits(double a, double b) { return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b); }
} // namespace

TEST_CASE(
    "motion: a base advanced with its heading's cosine and sine kept reaches the poses worked out afresh, bit for bit",
    "[devices]") {
  // Straight stretches, turns in place and arcs, across ±π (where the heading is folded and the
  // kept values must be dropped), from +0.0 and -0.0.
  RngStream rng(23, "stretches");
  for (const double start_heading : {0.0, -0.0, 3.1, -3.1, 1.0}) {
    Pose kept{Vec2(0.5, -0.25), start_heading}, fresh = kept;
    HeadingTrig trig;
    for (int step = 0; step < 20000; ++step) {
      const std::uint64_t kind = rng.below(3);
      const double v = kind == 1 ? 0.0 : -0.3 + 0.6 * rng.uniform01();
      const double w = kind == 0 ? 0.0 : (rng.below(2) == 0 ? 1.0 : -1.0) * (0.05 + 2.0 * rng.uniform01());
      for (int a = 0; a < 1 + static_cast<int>(rng.below(5)); ++a) { // several advances a stretch
        const double dt = rng.below(8) == 0 ? 0.0 : 0.001 * static_cast<double>(1 + rng.below(2000));
        kept = Motion{kept, v, w}.at(dt, trig);
        fresh = at_afresh(Motion{fresh, v, w}, dt);
        REQUIRE(same_bits(kept.position.x(), fresh.position.x()));
        REQUIRE(same_bits(kept.position.y(), fresh.position.y()));
        REQUIRE(same_bits(kept.heading_rad, fresh.heading_rad));
      }
    }
  }
}
