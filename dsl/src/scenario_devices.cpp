// The parse step's devices: the room ([world]), the robot's base, E-stop and sensor groups
// ([robot]), the execution cycle's timing ([timing]) and the classifier bus ([bus]).
#include "scenario_sections.hpp"

#include <cmath>
#include <limits>

namespace dqlcs::dsl {

namespace {

using devices::deg;

SimTime ms(double v) { return SimTime::from_seconds(v / 1000.0); }

void read_sonar(TableReader& r, devices::SonarDef& s) {
  double fov = devices::to_deg(s.fov_rad);
  if (r.number_into("fov_deg", fov, 0.0, 179.0, true)) s.fov_rad = deg(fov);
  r.number_into("min_range_m", s.min_range_m, 0.0, 1e3);
  r.number_into("max_range_m", s.max_range_m, 0.0, 1e3, true);
  r.number_into("range_unit_m", s.range_unit_m, 0.0, 1e3, true);
  std::int64_t bits = s.range_bits;
  if (r.integer_into("range_bits", bits, 2, 4)) s.range_bits = static_cast<std::uint8_t>(bits);
  r.number_into("speed_of_sound_mps", s.speed_of_sound_mps, 1.0, 1e5);
  r.number_into("miss_probability", s.miss_probability, 0.0, 1.0);
}

void read_ir(TableReader& r, devices::IrDetectorDef& d) {
  double fov = devices::to_deg(d.fov_rad);
  if (r.number_into("fov_deg", fov, 0.0, 179.0, true)) d.fov_rad = deg(fov);
  r.number_into("range_m", d.range_m, 0.0, 1e3, true);
  std::int64_t f = d.frequency;
  if (r.integer_into("frequency", f, 1, 15)) d.frequency = static_cast<int>(f);
}

void read_bumper(TableReader& r, devices::BumperDef& b) {
  double fov = devices::to_deg(b.fov_rad);
  if (r.number_into("fov_deg", fov, 0.0, 179.0, true)) b.fov_rad = deg(fov);
  r.number_into("range_m", b.range_m, 0.0, 10.0, true);
}

/// Reads the optional sub-table `key` of `r` into `def` with `read`.
template <class Def>
void read_sub_table(TableReader& r, std::string_view key, Def& def, void (*read)(TableReader&, Def&)) {
  if (auto t = r.table(key)) {
    TableReader sub(*t, r.name(key), r.diags());
    read(sub, def);
  }
}

/// Reads the optional sub-tables sonar, goal1, goal2, bumper of `r` into `g`.
void read_group_sensors(TableReader& r, devices::SensorGroupDef& g) {
  read_sub_table(r, "sonar", g.sonar, read_sonar);
  read_sub_table(r, "goal1", g.goal1, read_ir);
  read_sub_table(r, "goal2", g.goal2, read_ir);
  read_sub_table(r, "bumper", g.bumper, read_bumper);
}

} // namespace

namespace sections {

void read_world(TableReader& r, ScenarioSpec& s) {
  r.each_table("beacons", [&](const toml::table& t, const std::string& p) {
    TableReader b(t, p, r.diags());
    devices::Beacon beacon;
    if (auto v = b.string("name", true)) beacon.name = v->value;
    const auto position = b.vec2("position_m", true);
    if (position) beacon.position = position->value;
    s.beacon_locs.push_back(position ? position->loc : loc_of(t));
    std::int64_t f = beacon.frequency;
    if (b.integer_into("frequency", f, 1, 15)) beacon.frequency = static_cast<int>(f);
    b.number_into("radius_m", beacon.radius_m, 0.0, 100.0, true);
    s.map.beacons.push_back(beacon);
  });
  r.each_table("circles", [&](const toml::table& t, const std::string& p) {
    TableReader c(t, p, r.diags());
    devices::CircleObstacle circle;
    if (auto v = c.string("name")) circle.name = v->value;
    if (auto v = c.vec2("center_m", true)) circle.center = v->value;
    c.number_into("radius_m", circle.radius_m, 0.0, 1e3, true, true);
    s.map.circles.push_back(circle);
  });
  r.each_table("walls", [&](const toml::table& t, const std::string& p) {
    TableReader w(t, p, r.diags());
    devices::WallSegment wall;
    if (auto v = w.string("name")) wall.name = v->value;
    auto from = w.vec2("from_m", true);
    auto to = w.vec2("to_m", true);
    if (from) wall.from = from->value;
    if (to) wall.to = to->value;
    if (from && to && from->value == to->value)
      r.diags().error(to->loc, fmt::format("{}: a wall needs two different end points", p));
    s.map.walls.push_back(wall);
  });
}

void read_robot(TableReader& r, ScenarioSpec& s) {
  r.number_into("radius_m", s.robot.radius_m, 0.0, 10.0, true);
  if (auto t = r.table("base")) {
    TableReader b(*t, r.name("base"), r.diags());
    b.number_into("translation_mps_per_count", s.robot.base.translation_mps_per_count, 0.0, 1.0, true);
    double dps = devices::to_deg(s.robot.base.rotation_radps_per_count);
    if (b.number_into("rotation_degps_per_count", dps, 0.0, 100.0, true))
      s.robot.base.rotation_radps_per_count = deg(dps);
  }
  if (auto t = r.table("estop")) {
    TableReader e(*t, r.name("estop"), r.diags());
    e.number_into("clearance_m", s.robot.estop.clearance_m, 0.0, 10.0);
    e.retired("poll_ms", "the E-stop fires at the computed time of first contact (remove the key)");
  }
  // Defaults for every group, then each group's own overrides on top.
  devices::SensorGroupDef defaults;
  read_group_sensors(r, defaults);
  const toml::array* groups = r.array("groups", true);
  if (groups != nullptr) {
    s.groups_loc = loc_of(*groups);
    if (groups->empty() || groups->size() > kMaxSensorGroups)
      r.diags().error(loc_of(*groups), fmt::format("robot.groups must hold 1 to {} sensor groups", kMaxSensorGroups));
  }
  r.each_table("groups", [&](const toml::table& t, const std::string& p) {
    TableReader g(t, p, r.diags());
    devices::SensorGroupDef group = defaults;
    if (auto v = g.string("name", true)) group.name = v->value;
    if (auto v = g.vec2("offset_m")) group.offset_m = v->value;
    double angle = 0.0;
    if (g.number_into("angle_deg", angle, -180.0, 180.0)) group.angle_rad = deg(angle);
    read_group_sensors(g, group);
    s.group_locs.push_back(g.loc());
    s.robot.groups.push_back(group);
  });
}

void read_timing(TableReader& r, devices::TimingDef& t) {
  std::int64_t v = t.modem.baud;
  if (r.integer_into("modem_baud", v, 50, 10'000'000)) t.modem.baud = static_cast<std::uint32_t>(v);
  v = t.modem.bits_per_char;
  if (r.integer_into("modem_bits_per_char", v, 5, 16)) t.modem.bits_per_char = static_cast<std::uint32_t>(v);
  double d = t.modem.latency.milliseconds();
  if (r.number_into("modem_latency_ms", d, 0.0, 1e6)) t.modem.latency = ms(d);
  v = t.base_link.baud;
  if (r.integer_into("base_baud", v, 50, 10'000'000)) t.base_link.baud = static_cast<std::uint32_t>(v);
  v = t.base_link.bits_per_char;
  if (r.integer_into("base_bits_per_char", v, 5, 16)) t.base_link.bits_per_char = static_cast<std::uint32_t>(v);
  d = t.toggle_time.milliseconds();
  if (r.number_into("toggle_ms", d, 0.0, 1e6)) t.toggle_time = ms(d);
  d = t.package_time.milliseconds();
  if (r.number_into("package_ms", d, 0.0, 1e6)) t.package_time = ms(d);
  d = t.host_compute.milliseconds();
  if (r.number_into("host_compute_ms", d, 0.0, 1e6)) t.host_compute = ms(d);
  d = t.hold.seconds();
  if (r.number_into("hold_s", d, 0.0, 1e4)) t.hold = SimTime::from_seconds(d);
  r.number_into("stall_factor", t.stall_factor, 0.0, 1e3);
  r.number_into("modem_loss_probability", t.faults.loss_probability, 0.0, 0.5);
  r.number_into("modem_corruption_probability", t.faults.corruption_probability, 0.0, 0.5);
  d = t.faults.ack_timeout.milliseconds();
  if (r.number_into("ack_timeout_ms", d, 0.0, 1e6)) t.faults.ack_timeout = ms(d);
  v = t.faults.max_retransmissions;
  if (r.integer_into("max_retransmissions", v, 0, 1000)) t.faults.max_retransmissions = static_cast<std::uint32_t>(v);
  v = t.faults.link_failure_after;
  if (r.integer_into("link_failure_after", v, 1, 1000)) t.faults.link_failure_after = static_cast<std::uint32_t>(v);
  d = t.trial_limit.seconds();
  if (r.number_into("trial_limit_s", d, 0.0, 1e6, true)) t.trial_limit = SimTime::from_seconds(d);
}

void read_bus(TableReader& r, devices::BusDef& b) {
  r.number_into("bit_rate_bps", b.bit_rate_bps, 300.0, 1e9);
  std::int64_t v = b.frame_overhead_bits;
  if (r.integer_into("frame_overhead_bits", v, 0, 10'000)) b.frame_overhead_bits = static_cast<std::uint32_t>(v);
  if (auto a = r.choice("access", {"priority", "collide"}))
    b.access = a->value == "collide" ? devices::BusAccess::collide : devices::BusAccess::priority;
  double d = b.slot.milliseconds();
  if (r.number_into("slot_ms", d, 0.001, 1e4)) b.slot = ms(d);
  v = b.max_attempts;
  if (r.integer_into("max_attempts", v, 1, 1000)) b.max_attempts = static_cast<std::uint32_t>(v);
  r.number_into("loss_probability", b.loss_probability, 0.0, 1.0);
}

} // namespace sections

} // namespace dqlcs::dsl
