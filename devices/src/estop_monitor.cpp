#include "dqlcs/devices/estop_monitor.hpp"

#include "dqlcs/devices/motion.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <span>

namespace dqlcs::devices {

void EstopMonitor::on_motion_changed() {
  if (arena_ != nullptr) arena_->moved(self_, sched_.now());
  solve();
  if (arena_ != nullptr) arena_->tell_neighbours(self_);
}

void EstopMonitor::power_off() {
  powered_ = false;
  ++generation_;
  if (arena_ != nullptr) {
    arena_->moved(self_, sched_.now());
    arena_->tell_neighbours(self_);
  }
}

void EstopMonitor::solve() {
  ++generation_;
  if (contact_ || !powered_) return; // latched until the trial ends, or dead
  const SimTime now = sched_.now();
  // Solved on the stretch from where it began (the last change of velocities): solving again for a
  // neighbour neither advances the base nor changes the numbers, so they owe nothing to far robots.
  const SimTime since = base_.stretch_start();
  constexpr double kNever = 1e8; // seconds: beyond any trial (SimTime holds ~292 years)
  // The first whole nanosecond at or after `s` seconds from `from`.
  const auto after = [](SimTime from, double s) -> std::optional<SimTime> {
    if (!(s <= kNever)) return std::nullopt;
    return from + SimTime::from_ns(static_cast<std::int64_t>(std::ceil(s * 1e9)));
  };
  const auto keep_min = [](std::optional<SimTime>& best, std::optional<SimTime> t) {
    if (t && (!best || *t < *best)) best = t;
  };
  std::optional<SimTime> trip_at, look_again_at;
  if (const auto t =
          first_contact(map_, base_.stretch_at(since), radius_m_, def_.clearance_m, &base_.kept_heading_trig()))
    trip_at = after(since, *t);
  if (arena_ != nullptr && arena_->others_present(self_)) {
    // Robots beyond the candidates cannot come near before the epoch ends: look again then.
    const SimTime end = arena_->epoch_end(now);
    look_again_at = end;
    for (const std::size_t j : arena_->contact_candidates(self_, now)) {
      const B12Base& other = arena_->base(j);
      // Both stretches hold from the later of their starts: solved from there, the contact found
      // does not depend on when it is solved, nor on who else moved meanwhile.
      SimTime from = std::max(since, other.stretch_start());
      const double reach = radius_m_ + arena_->body(j).radius_m + def_.clearance_m;
      PairContact c = pair_contact(base_.stretch_at(from), other.stretch_at(from), reach, (end - from).seconds());
      if (!c.contact && c.t_s < (end - from).seconds() && after(from, c.t_s) <= now) {
        from = now; // a grazing arc the steps gave up on before now: on from here
        c = pair_contact(base_.stretch_at(from), other.stretch_at(from), reach, (end - from).seconds());
      }
      const double horizon_s = (end - from).seconds();
      if (c.contact)
        keep_min(trip_at, after(from, c.t_s));
      else if (c.t_s < horizon_s) // a grazing pass, not yet decided
        keep_min(look_again_at, after(from, c.t_s));
    }
  }
  if (trip_at && (!look_again_at || *trip_at <= *look_again_at))
    sched_.schedule_at(std::max(*trip_at, now), *this, Event::trip, generation_, Priority::interrupt);
  else if (look_again_at)
    sched_.schedule_at(std::max(*look_again_at, now + SimTime::from_ns(1)), *this, Event::look_again, generation_,
                       Priority::interrupt);
}

const WorldMap& EstopMonitor::seen() {
  if (arena_ == nullptr) return map_;
  // At a trip the nearest object is within the clearance: robots farther than that need not be seen.
  constexpr double kMargin = 0.05; // m
  const Sector around{Cone{base_.pose().position, 0.0, std::numbers::pi}, radius_m_ + def_.clearance_m + kMargin};
  return arena_->view(self_, sched_.now(), std::span(&around, 1));
}

void EstopMonitor::on_event(std::uint32_t kind, std::uint64_t generation) {
  if (generation != generation_) return; // the base changed course since this contact was solved
  if (kind == look_again) {
    solve();
    return;
  }
  base_.advance_to(sched_.now());
  const Pose& p = base_.pose();
  const WorldMap& map = seen();
  const std::size_t object = nearest_object(map, p.position, radius_m_);
  contact_ = EstopContact{object_name(map, object), nearest_point(map, object, p.position), p};
  trace_.record({.phase = Phase::estop,
                 .start = sched_.now(),
                 .end = sched_.now(),
                 .x_m = p.position.x(),
                 .y_m = p.position.y(),
                 .heading_rad = p.heading_rad,
                 .object = arena_ != nullptr ? arena_->trace_object(map, object) : static_cast<std::uint32_t>(object)});
  line_.estop_interrupt();
}

} // namespace dqlcs::devices
