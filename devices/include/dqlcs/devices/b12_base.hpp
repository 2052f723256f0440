#pragma once
// The RWI B12 synchro-drive base (§5.1, §5.1.5): translation along the heading and rotation in
// place, independently, at the last commanded velocities until changed. Motion between events
// is integrated exactly (straight lines, in-place turns and circular arcs).
#include "dqlcs/core/sim_time.hpp"
#include "dqlcs/core/task.hpp"
#include "dqlcs/devices/geometry.hpp"
#include "dqlcs/devices/motion.hpp"
#include "dqlcs/devices/protocol.hpp"

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

namespace dqlcs::devices {

struct B12Def {
  double translation_mps_per_count = 0.001;   ///< TV parameter unit: m/s per count (ours)
  double rotation_radps_per_count = deg(0.1); ///< RV parameter unit: rad/s per count (ours)
};

/// A command's text (Table 5.1), held in place: at most "TV hhhh"'s seven characters. The host
/// writes a cycle's commands with neither the heap nor a copy call for each (#32).
class CommandText {
public:
  static constexpr std::size_t capacity = protocol::velocity_chars;
  constexpr CommandText() = default;
  /// From a literal of at most `capacity` characters ("KI").
  template <std::size_t N>
  requires(N >= 1 && N - 1 <= capacity) constexpr CommandText(const char (&text)[N])
      : size_(static_cast<std::uint8_t>(N - 1)) { // NOLINT: as a literal
    for (std::size_t i = 0; i + 1 < N; ++i) chars_[i] = text[i];
  }
  [[nodiscard]] constexpr std::string_view view() const { return {chars_.data(), size_}; }
  /// The characters, to fill in digits in place.
  [[nodiscard]] constexpr char* data() { return chars_.data(); }
  friend constexpr bool operator==(const CommandText& a, std::string_view b) { return a.view() == b; }

private:
  std::array<char, capacity> chars_{};
  std::uint8_t size_ = 0;
};

/// Table 5.1's command text for a motor command: "T+"/"T-"/"R+"/"R-" and "TV hhhh"/"RV hhhh".
CommandText direction_command(const MotorCommand& m);
CommandText velocity_command(const MotorCommand& m);

class B12Base {
public:
  enum class Result : std::uint8_t { ok, unknown_command, bad_argument };

  B12Base(B12Def def, Pose start, SimTime now);

  /// Moves the base along its current velocities up to time t (t >= the last time).
  void advance_to(SimTime t);
  [[nodiscard]] const Pose& pose() const { return pose_; }
  /// The cosine and sine of pose()'s heading (worked out at most once a heading).
  [[nodiscard]] const HeadingTrig& heading_trig() {
    heading_trig_.of(pose_.heading_rad);
    return heading_trig_;
  }
  /// The heading trigonometry the base holds now, without working any out: pose()'s, or an
  /// earlier heading's (HeadingTrig says which).
  [[nodiscard]] const HeadingTrig& kept_heading_trig() const { return heading_trig_; }
  [[nodiscard]] SimTime time() const { return time_; }

  /// Interprets one command (without its terminator) at time `at`: T+ T- TV hhhh R+ R- RV hhhh KI.
  /// Without power it does nothing.
  Result execute(std::string_view command, SimTime at);
  /// The robot breaks down at `at` (§4.2.1): the base stops dead and takes no command after.
  void power_off(SimTime at);

  /// Signed translation velocity, m/s (+ forward).
  [[nodiscard]] double translation_velocity() const { return v_mps_; }
  /// Signed rotation velocity, rad/s (+ counter-clockwise; R+ is clockwise).
  [[nodiscard]] double rotation_velocity() const { return w_radps_; }
  /// The stretch of motion from the current pose at the current velocities.
  [[nodiscard]] Motion motion() const { return Motion{pose_, translation_velocity(), rotation_velocity()}; }
  /// The stretch of motion from time t (>= time()) on, without advancing the base: how another
  /// robot sees it (arena.hpp).
  [[nodiscard]] Motion motion_at(SimTime t) const {
    return Motion{motion().at((t - time_).seconds()), translation_velocity(), rotation_velocity()};
  }
  /// When the stretch of constant velocities the base is on began: the last command that changed
  /// them, or when it was placed.
  [[nodiscard]] SimTime stretch_start() const { return stretch_time_; }
  /// The stretch from time t (>= stretch_start()) on, reckoned from where the stretch began, not
  /// from the last advance: the same numbers however often the base was advanced since
  /// (the E-stop's contacts, estop_monitor.hpp).
  [[nodiscard]] Motion stretch_at(SimTime t) const {
    const Motion stretch{stretch_pose_, stretch_v_, stretch_w_};
    return Motion{stretch.at((t - stretch_time_).seconds()), stretch.v_mps, stretch.w_radps};
  }
  [[nodiscard]] bool moving() const { return translation_count_ != 0 || rotation_count_ != 0; }

private:
  Result interpret(std::string_view command);
  /// Works the velocities out from the directions and counts, after each command (#32).
  void set_velocities();
  /// The velocities changed: a new stretch begins where the base is.
  void begin_stretch();

  B12Def def_;
  Pose pose_;
  SimTime time_;
  HeadingTrig heading_trig_;                 ///< pose_'s heading's cosine and sine, once a heading (motion.hpp)
  Pose stretch_pose_;                        ///< where the current stretch began
  SimTime stretch_time_;                     ///< and when
  double stretch_v_ = 0.0, stretch_w_ = 0.0; ///< its velocities (m/s, rad/s)
  bool translate_positive_ = true;
  bool rotate_clockwise_ = true;
  std::uint16_t translation_count_ = 0;
  std::uint16_t rotation_count_ = 0;
  double v_mps_ = 0.0, w_radps_ = 0.0; ///< the velocities the directions and counts give (m/s, rad/s)
  bool powered_ = true;
};

} // namespace dqlcs::devices
