#include "dqlcs/devices/b12_base.hpp"

#include <cassert>
#include <cmath>

namespace dqlcs::devices {

// Both written in place, character by character: a command a cycle, no concatenation (#32).
CommandText direction_command(const MotorCommand& m) {
  CommandText t("T+");
  if (m.axis == Axis::rotation) t.data()[0] = 'R';
  if (!m.positive) t.data()[1] = '-';
  return t;
}

CommandText velocity_command(const MotorCommand& m) {
  CommandText t("TV 0000");
  if (m.axis == Axis::rotation) t.data()[0] = 'R';
  write_hex4(m.velocity, t.data() + 3);
  return t;
}

B12Base::B12Base(B12Def def, Pose start, SimTime now)
    : def_(def), pose_(start), time_(now), stretch_pose_(start), stretch_time_(now) {
  set_velocities();
}

void B12Base::begin_stretch() {
  stretch_pose_ = pose_;
  stretch_time_ = time_;
  stretch_v_ = translation_velocity();
  stretch_w_ = rotation_velocity();
}

void B12Base::set_velocities() {
  v_mps_ = (translate_positive_ ? 1.0 : -1.0) * def_.translation_mps_per_count * translation_count_;
  w_radps_ = (rotate_clockwise_ ? -1.0 : 1.0) * def_.rotation_radps_per_count * rotation_count_;
}

void B12Base::advance_to(SimTime t) {
  assert(t >= time_);
  const double dt = (t - time_).seconds();
  time_ = t;
  if (dt == 0.0) return;
  pose_ = motion().at(dt, heading_trig_);
}

void B12Base::power_off(SimTime at) {
  advance_to(at);
  translation_count_ = 0;
  rotation_count_ = 0;
  powered_ = false;
  set_velocities();
  begin_stretch();
}

B12Base::Result B12Base::execute(std::string_view c, SimTime at) {
  advance_to(at);
  if (!powered_) return Result::ok;
  const Result r = interpret(c);
  set_velocities();
  if (translation_velocity() != stretch_v_ || rotation_velocity() != stretch_w_) begin_stretch();
  return r;
}

B12Base::Result B12Base::interpret(std::string_view c) {
  if (c == "T+" || c == "T-") {
    translate_positive_ = c[1] == '+';
    return Result::ok;
  }
  if (c == "R+" || c == "R-") {
    rotate_clockwise_ = c[1] == '+';
    return Result::ok;
  }
  if (c == "KI") {
    translation_count_ = 0;
    rotation_count_ = 0;
    return Result::ok;
  }
  if (c.size() >= 2 && (c.substr(0, 2) == "TV" || c.substr(0, 2) == "RV")) {
    const auto value = c.size() == 7 && c[2] == ' ' ? hex4_value(c.substr(3)) : std::nullopt;
    if (!value) return Result::bad_argument;
    (c[0] == 'T' ? translation_count_ : rotation_count_) = *value;
    return Result::ok;
  }
  return Result::unknown_command;
}

} // namespace dqlcs::devices
