#pragma once
// The Q-learning classifier system of §4.1.3, §5.3.4 and §5.3.6: cost minimisation, Q-values start
// at q_init (0 in the thesis) and never fall below 0, the lowest Q is the best rule.
#include "dqlcs/core/classifier.hpp"
#include "dqlcs/core/rng.hpp"

#include <optional>
#include <string>
#include <vector>

namespace dqlcs {

struct QlcsParams {
  double alpha = 0.5;         ///< learning factor α, 0 <= α <= 1 (the thesis gives no value; ours)
  double gamma = 0.9;         ///< discount factor γ, 0 <= γ <= 1 (ours)
  double epsilon = 0.1;       ///< probability of a uniformly random eligible rule (§5.3.4: 10%)
  double q_init = 0.0;        ///< initial Q of every classifier (§5.3.6: 0)
  bool learning = true;       ///< false: Q-values are frozen, updates only report
  bool first_on_ties = false; ///< true: ties among the lowest go to the first in classifier order
};

/// The outcome of one update of the classifier chosen in the previous clock cycle.
struct QUpdate {
  std::uint32_t rule = 0;
  double cost = 0.0;
  double next_value = 0.0; ///< V(y) = min_b Q(y, b); 0 when terminal
  double q_before = 0.0;
  double q_after = 0.0;
};

/// The name of module `module`'s random stream under the scenario seed.
inline std::string learner_stream_name(const std::string& module) { return "learner." + module; }

class Qlcs {
public:
  Qlcs(std::string name, RuleBase rules, QlcsParams params, RngStream rng);

  [[nodiscard]] const std::string& name() const { return name_; }
  [[nodiscard]] const RuleBase& rules() const { return rules_; }
  RuleBase& rules() { return rules_; }
  [[nodiscard]] const QlcsParams& params() const { return params_; }
  void set_learning(bool on) { params_.learning = on; }
  void set_epsilon(double e) { params_.epsilon = e; }
  void set_first_on_ties(bool on) { params_.first_on_ties = on; }

  /// Steps 2, 3 and 11 of §4.1.3: the eligible set of `state` (covering if empty), then the
  /// lowest-Q rule with probability 1-ε (ties broken uniformly at random, or to the first with
  /// first_on_ties), else a uniformly random eligible rule. Draws exactly one Bernoulli, then one
  /// index when there is a choice to make.
  std::uint32_t select(std::uint32_t state);
  /// V(state) = lowest Q among the classifiers matching `state` (covering if none match).
  double value(std::uint32_t state);
  /// Step 10: Q(s,a) <- (1-α)Q(s,a) + α(c + γV(y)), V(y) = 0 when `next_state` is nullopt
  /// (the goal was reached or the trial ended on the E-stop); the result is clamped at 0.
  QUpdate update(std::uint32_t rule, double cost, std::optional<std::uint32_t> next_state);
  /// The learner's own random stream (ε-greedy draws and ties), for a checkpoint.
  RngStream& rng() { return rng_; }

private:
  void eligible_or_cover(std::uint32_t state);

  std::string name_;
  RuleBase rules_;
  QlcsParams params_;
  RngStream rng_;
  std::vector<std::uint32_t> eligible_;
  std::vector<std::uint32_t> best_;
};

} // namespace dqlcs
