#pragma once
// The Q-learning classifier system of §4.1.3, §5.3.4 and §5.3.6: cost minimisation, Q-values start
// at q_init (0 in the thesis) and never fall below 0, the lowest Q is the best rule.
#include "dqlcs/core/classifier.hpp"
#include "dqlcs/core/rng.hpp"

#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace dqlcs {

/// How the greedy choice is made among eligible rules of equally lowest Q (§5.3.4 leaves it open).
enum class TieBreak : std::uint8_t {
  random,       ///< uniformly at random, a fresh draw from the module's stream each time (a learning module)
  first,        ///< the first in classifier order: the thesis's literal reading for a frozen module (§6.2.2.3)
  fixed_random, ///< uniformly at random, drawn once per condition: the same rule every time (set_ties' seed)
  /// First on ties, except that each condition none of whose rules was ever updated chooses an
  /// output string of its own, one that no updated condition's best rule uses (see set_ties).
  unused_string,
};

struct QlcsParams {
  double alpha = 0.5;               ///< learning factor α, 0 <= α <= 1 (the thesis gives no value; ours)
  double gamma = 0.9;               ///< discount factor γ, 0 <= γ <= 1 (ours)
  double epsilon = 0.1;             ///< probability of a uniformly random eligible rule (§5.3.4: 10%)
  double q_init = 0.0;              ///< initial Q of every classifier (§5.3.6: 0)
  bool learning = true;             ///< false: Q-values are frozen, updates only report
  TieBreak ties = TieBreak::random; ///< among the lowest; a session may change it for a frozen module
  /// Structural credit (§7, ours): each update also moves, by this fraction of α, the Q of every
  /// classifier with the same action whose condition differs from the updated one's in 1 to
  /// `structural_distance` positions (a symbol of {0,1,#} each). 0: none, the thesis.
  double structural_weight = 0.0;
  std::uint32_t structural_distance = 1;
  /// Rule discovery (§3.7 for the QLCS, ours): a bounded list, '#' in covering conditions, and
  /// the genetic algorithm in the match set, where low Q is high strength. All off: the thesis.
  RuleDiscovery discovery{};
};

/// Positions at which two conditions of one length hold different symbols ('#' counts as one).
int symbol_distance(const Condition& a, const Condition& b);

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
  /// From now on, ties are broken by `t`. fixed_random draws each condition's rule from
  /// `fixed_seed` and the state alone (not from the module's stream: the same rule however
  /// often and in whatever order states are met). unused_string looks at the exact conditions of
  /// the rule base as it is now (a general one takes no part): the conditions with an updated rule keep their
  /// best rule (first on ties); the others, in ascending order, each get the next output string,
  /// ascending, that none of those best rules emits, while any is left; the rest, first on ties.
  void set_ties(TieBreak t, std::uint64_t fixed_seed = 0);
  /// With TieBreak::unused_string: the output string of its own that a state with no updated
  /// rule emits (see set_ties); nullopt for any other state or tie-break.
  [[nodiscard]] std::optional<std::uint32_t> own_string(std::uint32_t state) const;

  /// Steps 2, 3 and 11 of §4.1.3: the eligible set of `state` (covering the actions it lacks,
  /// see genetic_step), then the lowest-Q rule with probability 1-ε (ties broken as params().ties
  /// says), else a uniformly random eligible rule. Draws exactly one Bernoulli, then, with
  /// TieBreak::random, one index when there is a choice to make. While learning, every
  /// `ga_period`-th selection of a trial is followed by a genetic step in that eligible set.
  std::uint32_t select(std::uint32_t state);
  /// V(state) = lowest Q among the classifiers matching `state` (covering as select does).
  double value(std::uint32_t state);
  /// A trial begins: the count of selections that schedules the genetic step starts again, and
  /// no rule is awaiting its update (so that a checkpoint between trials holds the whole state).
  void begin_trial();
  /// The update of `rule`, chosen by select, will not come (its choice was not executed).
  void withdraw(std::uint32_t rule);
  /// Step 10: Q(s,a) <- (1-α)Q(s,a) + α(c + γV(y)), V(y) = 0 when `next_state` is nullopt
  /// (the goal was reached or the trial ended on the E-stop); the result is clamped at 0. With
  /// structural credit, the close classifiers then get Q <- Q + wα(c + γV(y) − Q), clamped at 0,
  /// and no visit.
  QUpdate update(std::uint32_t rule, double cost, std::optional<std::uint32_t> next_state);
  /// The learner's own random stream (ε-greedy draws and ties), for a checkpoint.
  RngStream& rng() { return rng_; }

  /// The covering operator (§3.7.1): when the classifiers matching `state` lack some action,
  /// one classifier per missing action, in ascending order, all with one condition: `state`
  /// with each bit '#' by chance cover_hash (a draw a bit, none when it is 0), at Q = q_init.
  /// The genetic step (§3.7.2), in the eligible set of `state`: two parents among its visited
  /// classifiers by the wheel on 1/(1+Q) (low cost to go is high strength); with chance
  /// `crossover` their genomes (condition, then action bits) swap tails at a point over 1..L−1;
  /// each symbol mutates with chance `mutation` (a condition's between '#' and the state's bit,
  /// so an offspring still matches; an action bit flips); each offspring, at the parents' mean
  /// Q and no visits, joins the list unless a classifier of its condition and action is there.
  /// A birth at capacity replaces the weakest classifier: the fewest visits, then the highest Q,
  /// then the first, never one of the eligible set, a rule awaiting its update, a parent or the
  /// other offspring (when all are, the list grows past capacity rather than lose them).
  void genetic_step(std::uint32_t state);

private:
  void eligible_or_cover(std::uint32_t state);
  /// Puts `c` in the list (see genetic_step) and returns its index; `keep` is never replaced.
  std::uint32_t place(Classifier c, const std::vector<std::uint32_t>& keep);
  std::uint32_t choose(std::uint32_t state);

  std::string name_;
  RuleBase rules_;
  QlcsParams params_;
  RngStream rng_;
  std::vector<std::uint32_t> eligible_;
  std::vector<std::uint32_t> best_;
  std::vector<bool> offered_;    ///< eligible_or_cover's scratch: the actions the eligible set offers
  std::uint64_t fixed_seed_ = 0; ///< TieBreak::fixed_random
  std::vector<std::pair<std::uint32_t, std::uint32_t>> own_string_; ///< unused_string: (state, action), by state
  std::vector<std::uint32_t> awaiting_; ///< rules chosen this trial and not yet updated: never replaced
  std::uint32_t selections_ = 0;        ///< this trial's, for the genetic step's schedule
};

} // namespace dqlcs
