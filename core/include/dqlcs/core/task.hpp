#pragma once
// What a learning task is made of, in terms of decoded sensor values only (grounded learning):
// the input interface (§5.3.2), the penalties of Table 6.1, the goal as a conjunction of sensor
// conditions (§6), and the output interface's action look-up tables (§5.3.3, Fig. 5.11).
#include "dqlcs/core/sensor_packet.hpp"

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace dqlcs {

enum class SensorKind : std::uint8_t { range, goal1, goal2, obstacle };

/// One decoded sensor value: a group's range or one of its three bits.
struct SensorRef {
  std::uint8_t group = 0;
  SensorKind kind = SensorKind::range;
  bool operator==(const SensorRef&) const = default;
};

/// The value of a sensor in a decoded message (a range 0..15, or a bit 0/1).
std::uint32_t sensor_value(const Percept& p, SensorRef s);

/// Bits of a sensor in a condition (§5.3.2): a range is `range_bits` wide (2, 3 or 4; §5.1.3),
/// a detector or bumper one bit.
constexpr std::uint8_t sensor_width(SensorRef s, std::uint8_t range_bits) {
  return s.kind == SensorKind::range ? range_bits : std::uint8_t{1};
}

/// One penalty term of Table 6.1.
struct PenaltyTerm {
  enum class Kind : std::uint8_t {
    per_unit,   ///< cost = amount × sensor value (e.g. 10 × middle range)
    when_equal, ///< cost = amount when the sensor value equals `value` (e.g. 50 when middle Goal #2 reads 0)
  };
  std::string name; ///< for reports and, later, for routing terms to modules
  SensorRef sensor;
  Kind kind = Kind::per_unit;
  double amount = 0.0; ///< >= 0: all reinforcement is a penalty (§5.3.6)
  std::uint32_t value = 0;
  std::vector<std::uint32_t> modules; ///< reward-vector routing: the modules this term is charged to
  [[nodiscard]] double cost(const Percept& p) const;
};

/// The immediate cost c(s,a), evaluated on the state that the action led to.
struct CostModel {
  std::vector<PenaltyTerm> terms;
  double estop_cost = 1000.0; ///< the "very high cost" of an E-stop (§5.1.4; the value is ours)

  [[nodiscard]] double cost(const Percept& p) const;
  /// The part of the cost routed to `module`: the terms that name it.
  [[nodiscard]] double cost_for(const Percept& p, std::uint32_t module) const;
};

/// One clause of the goal: lo <= sensor value <= hi.
struct GoalClause {
  SensorRef sensor;
  std::uint32_t lo = 0;
  std::uint32_t hi = 0;
};

/// The goal: a conjunction of clauses on decoded sensor values (the "docked" state of §6).
struct GoalTest {
  std::vector<GoalClause> clauses;
  [[nodiscard]] bool reached(const Percept& p) const;
};

enum class Axis : std::uint8_t { translation, rotation };

/// A B12 motion: direction command (T+/T- or R+/R-) then velocity command (TV/RV hhhh) (Table 5.1).
struct MotorCommand {
  Axis axis = Axis::translation;
  bool positive = true;       ///< T+ (forward) or R+ (clockwise)
  std::uint16_t velocity = 0; ///< the 4-hex-digit velocity parameter
  bool operator==(const MotorCommand&) const = default;
};

struct ActionEntry {
  std::string label; ///< human reading, e.g. "forward fast" (Table 6.3)
  MotorCommand command;
};

/// One robot-action look-up table; its size is a power of two so the index fills its bits.
struct ActionTable {
  Axis axis = Axis::translation;
  std::vector<ActionEntry> entries;
  [[nodiscard]] std::uint8_t bits() const;
};

/// The motions one action string stands for: one or two commands, executed in order.
struct RobotAction {
  MotorCommand commands[2]{};
  std::uint8_t count = 0;
};

/// Output interface (§5.3.3): the action string is the rotation index (if any) followed by the
/// translation index (if any), each an index into its table.
struct ActionCodec {
  std::optional<ActionTable> rotation;
  std::optional<ActionTable> translation;

  [[nodiscard]] std::uint8_t bits() const;
  [[nodiscard]] RobotAction decode(std::uint32_t action) const;
  /// "CW fast", "forward slow" or "CW fast, forward slow".
  [[nodiscard]] std::string label(std::uint32_t action) const;
};

} // namespace dqlcs
