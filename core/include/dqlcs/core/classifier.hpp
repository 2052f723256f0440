#pragma once
// Classifiers (§3.5, §5.3.1): a ternary condition over {0,1,#}, an action bit string and a
// strength, which in the QLCS is a Q-value (estimated cost to go, §5.3.6).
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace dqlcs {

/// Bit strings are held right-aligned in an integer, most significant (leftmost) bit first.
inline constexpr std::uint8_t kMaxConditionBits = 24;
inline constexpr std::uint8_t kMaxActionBits = 16;
/// A module that enumerates every rule (rules = "all") holds at most this many classifiers
/// (2^22, 128 MiB), and a scenario's such modules twice that together.
inline constexpr std::uint64_t kMaxEnumeratedRules = std::uint64_t{1} << 22;

/// A string of `length` bits rendered as '0'/'1', leftmost = most significant.
std::string bit_string(std::uint32_t bits, std::uint8_t length);

/// A condition over {0,1,#}: bit i matters when `care` has bit i set, and must then equal `bits`.
struct Condition {
  std::uint32_t care = 0;
  std::uint32_t bits = 0;
  std::uint8_t length = 0;

  static Condition exact(std::uint32_t state, std::uint8_t length);
  /// Parses "01#1"; nullopt for any other character or a length over kMaxConditionBits.
  static std::optional<Condition> parse(std::string_view text);

  [[nodiscard]] bool matches(std::uint32_t state) const { return (state & care) == bits; }
  [[nodiscard]] std::string to_string() const;
  /// Number of non-# positions (Holland's specificity numerator).
  [[nodiscard]] int specificity() const;
  bool operator==(const Condition&) const = default;
};

/// Rule discovery's settings (§3.7), the same for both learners: a bound on the list, the
/// chance of '#' in a covering condition, and the genetic algorithm's schedule and rates.
struct RuleDiscovery {
  /// n (eq. 3.2): at most this many classifiers; a birth then replaces the weakest (0: no bound).
  std::uint32_t capacity = 0;
  double cover_hash = 0.0;     ///< chance that a covering condition's bit is '#' (0: exact)
  std::uint32_t ga_period = 0; ///< a genetic step after every this many ticks (§3.7.2; 0: none)
  double crossover = 1.0;      ///< chance that the two offspring are crossed
  double mutation = 0.01;      ///< chance that a symbol of an offspring changes
};

struct Classifier {
  Condition condition;
  std::uint32_t action = 0;
  double q = 0.0;           ///< strength: Q-value, cost to go; >= 0 in the QLCS
  std::uint64_t visits = 0; ///< times this classifier's Q-value was updated
};

/// The classifier list of one learning module.
class RuleBase {
public:
  RuleBase(std::uint8_t condition_bits, std::uint8_t action_bits);
  /// Every (condition, action) pair with exact conditions, in classifier order: conditions in
  /// ascending binary, actions ascending within each (Tables 6.3 and 6.4 number them so).
  static RuleBase enumerate_all(std::uint8_t condition_bits, std::uint8_t action_bits, double q_init);
  /// A rule base holding exactly `rules`, in that order (e.g. read back from a saved file).
  static RuleBase from_rules(std::uint8_t condition_bits, std::uint8_t action_bits, std::vector<Classifier> rules);

  [[nodiscard]] std::uint8_t condition_bits() const { return condition_bits_; }
  [[nodiscard]] std::uint8_t action_bits() const { return action_bits_; }
  [[nodiscard]] std::size_t size() const { return rules_.size(); }
  [[nodiscard]] const std::vector<Classifier>& rules() const { return rules_; }
  Classifier& operator[](std::size_t i) { return rules_[i]; }
  const Classifier& operator[](std::size_t i) const { return rules_[i]; }

  /// True while the list is exactly enumerate_all's: every state has a classifier of each action.
  [[nodiscard]] bool dense() const { return dense_; }
  /// Indices of the classifiers whose condition matches `state`, in classifier order.
  void eligible(std::uint32_t state, std::vector<std::uint32_t>& out) const;
  /// Appends `c`, or puts it in place of classifier `i`.
  void add(Classifier c);
  void replace(std::size_t i, Classifier c);

private:
  std::uint8_t condition_bits_;
  std::uint8_t action_bits_;
  bool dense_ = false; ///< true while rules_ is exactly enumerate_all's list (index = state<<a | action)
  std::vector<Classifier> rules_;
};

} // namespace dqlcs
