#pragma once
// The B12's motion between two commands (§5.1.5): constant translation and rotation velocities
// trace a straight line, a turn in place or a circular arc, exactly. The E-stop's time of first
// contact is solved on that path, not found by polling.
#include "dqlcs/devices/geometry.hpp"

namespace dqlcs::devices {

/// A stretch of constant velocities from `start`.
struct Motion {
  Pose start;
  double v_mps = 0.0;   ///< translation along the heading (+ forward)
  double w_radps = 0.0; ///< rotation, + counter-clockwise
  /// Where the base is `t` seconds into the stretch (t >= 0).
  [[nodiscard]] Pose at(double t) const {
    HeadingTrig trig;
    return at(t, trig);
  }
  /// The same, with `trig` holding (or made to hold) the start heading's; on return it holds the
  /// arc's end heading's, unfolded (the next of() checks the heading's bits).
  [[nodiscard]] Pose at(double t, HeadingTrig& trig) const;
};

/// The first t >= 0 (seconds into the motion) at which the robot's footprint, a disc of
/// `radius_m` on the path, comes within `clearance_m` of an object of the map, i.e. the first t
/// with clearance(map, motion.at(t).position, radius_m) <= clearance_m; 0 when it starts there;
/// none when it never does. Solved in closed form: each object widened by radius + clearance
/// is cut by the line or the circle the base runs on. `start_trig`, when it holds the motion's very
/// start heading (bit for bit), gives that heading's cosine and sine instead of working them out.
[[nodiscard]] OptionalReal first_contact(const WorldMap& map, const Motion& motion, double radius_m, double clearance_m,
                                         const HeadingTrig* start_trig = nullptr);

} // namespace dqlcs::devices
