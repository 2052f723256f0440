#include "dqlcs/devices/motion.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>

namespace dqlcs::devices {
namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;

Vec2 unit(double angle) { return Vec2(std::cos(angle), std::sin(angle)); }

void keep_min(OptionalReal& best, double t) {
  if (t >= 0.0 && std::isfinite(t)) best.keep_min(t);
}

/// A disc (an object or a wall's end, widened) or a wall's two sides, widened: the shapes the
/// path is cut with. The footprint touches an object exactly when its centre reaches one.
struct Shapes {
  const WorldMap& map;
  double widen; ///< robot radius + clearance
  template <class Disc, class Side>
  void each(Disc&& disc, Side&& side) const {
    for (const auto& b : map.beacons) disc(b.position, b.radius_m + widen);
    for (const auto& c : map.circles) disc(c.center, c.radius_m + widen);
    for (const auto& w : map.walls) {
      disc(w.from, widen);
      disc(w.to, widen);
      const Vec2 e = w.to - w.from;
      const double length = e.norm();
      if (length == 0.0) continue;
      const Vec2 along = e / length;
      const Vec2 normal(-along.y(), along.x());
      side(w.from, along, normal, length, widen);
    }
  }
};

/// The straight path p(t) = p0 + t·u.
OptionalReal line_contact(const Shapes& shapes, const Vec2& p0, const Vec2& u) {
  OptionalReal best;
  const double uu = u.squaredNorm();
  shapes.each(
      [&](const Vec2& q, double r) { // |p0 - q + t u|² = r², the earlier root
        const Vec2 w = p0 - q;
        const double b = u.dot(w);
        const double disc = b * b - uu * (w.squaredNorm() - r * r);
        if (disc >= 0.0) keep_min(best, (-b - std::sqrt(disc)) / uu);
      },
      [&](const Vec2& a, const Vec2& along, const Vec2& normal, double length, double r) { // n·(p(t) - a) = ±r
        const double s0 = normal.dot(p0 - a);
        const double rate = normal.dot(u);
        if (rate == 0.0) return;
        for (const double side : {r, -r}) {
          const double t = (side - s0) / rate;
          const double lambda = along.dot(p0 + t * u - a);
          if (lambda >= 0.0 && lambda <= length) keep_min(best, t);
        }
      });
  return best;
}

/// The arc p(t) = c + ρ·(cos φ(t), sin φ(t)), φ(t) = φ0 + w t, with φ0 the angle of `r0` (the start
/// seen from c). Each angle is worked out with atan2 only once a shape is known to reach the
/// circle: most shapes never come within reach of it, and then their atan2, and φ0's, are never
/// needed (#32); where they are, the calls and their arguments are the same.
OptionalReal arc_contact(const Shapes& shapes, const Vec2& c, double rho, const Vec2& r0, double w) {
  OptionalReal best;
  std::optional<double> phi0;
  // The time at which the angle first reaches phi (mod 2π), going the way w turns.
  auto time_to = [&](double phi) {
    if (!phi0) phi0 = std::atan2(r0.y(), r0.x());
    double d = std::fmod((w > 0.0 ? phi - *phi0 : *phi0 - phi), kTwoPi);
    if (d < 0.0) d += kTwoPi;
    return d / std::abs(w);
  };
  // Both angles phi with cos(phi - axis) = k; `axis` is the angle of `toward`, worked out on
  // first need and kept.
  auto at_cosine = [&](const Vec2& toward, std::optional<double>& axis, double k, auto&& take) {
    if (k < -1.0 || k > 1.0) return;
    if (!axis) axis = std::atan2(toward.y(), toward.x());
    const double spread = std::acos(k);
    take(*axis + spread);
    take(*axis - spread);
  };
  shapes.each(
      [&](const Vec2& q, double r) { // |c + ρ u(φ) - q|² = r²
        const Vec2 d = q - c;
        const double dist = d.norm();
        if (dist == 0.0) return; // the arc keeps its distance to q: inside from the start, or never
        const double k = (rho * rho + dist * dist - r * r) / (2.0 * rho * dist);
        std::optional<double> axis;
        at_cosine(d, axis, k, [&](double phi) { keep_min(best, time_to(phi)); });
      },
      [&](const Vec2& a, const Vec2& along, const Vec2& normal, double length,
          double r) { // n·(c - a) + ρ cos(φ - β) = ±r, β the normal's angle
        const double s0 = normal.dot(c - a);
        std::optional<double> beta;
        for (const double side : {r, -r})
          at_cosine(normal, beta, (side - s0) / rho, [&](double phi) {
            const double lambda = along.dot(c + rho * unit(phi) - a);
            if (lambda >= 0.0 && lambda <= length) keep_min(best, time_to(phi));
          });
      });
  return best;
}

} // namespace

Pose Motion::at(double t, HeadingTrig& trig) const {
  Pose p = start;
  if (t == 0.0) return p;
  const double th = start.heading_rad;
  trig.of(th);
  if (w_radps == 0.0) {
    p.position += v_mps * t * Vec2(trig.cos, trig.sin);
  } else {
    // Constant v and ω trace a circular arc of radius v/ω.
    const double th1 = th + w_radps * t;
    const HeadingTrig end{th1, std::cos(th1), std::sin(th1)};
    p.position += (v_mps / w_radps) * Vec2(end.sin - trig.sin, trig.cos - end.cos);
    p.heading_rad = wrap_angle(th1);
    trig = end; // kept under th1: of() works the next start out afresh when wrap_angle folded it
  }
  return p;
}

OptionalReal first_contact(const WorldMap& map, const Motion& m, double radius_m, double clearance_m,
                           const HeadingTrig* start_trig) {
  const Vec2& p0 = m.start.position;
  if (clearance(map, p0, radius_m) <= clearance_m) return 0.0;
  if (m.v_mps == 0.0) return std::nullopt; // standing, or turning in place: the footprint stays put
  const Shapes shapes{map, radius_m + clearance_m};
  const bool kept = start_trig != nullptr && start_trig->holds(m.start.heading_rad);
  const Vec2 heading = kept ? Vec2(start_trig->cos, start_trig->sin) : unit(m.start.heading_rad);
  if (m.w_radps == 0.0) return line_contact(shapes, p0, m.v_mps * heading);
  const double k = m.v_mps / m.w_radps; // signed turning radius
  const Vec2 c = p0 + k * Vec2(-heading.y(), heading.x());
  return arc_contact(shapes, c, std::abs(k), p0 - c, m.w_radps);
}

} // namespace dqlcs::devices
