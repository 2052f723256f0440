#pragma once
// Classifiers shared between robots (§4.2.1, Gaff's DLCS): "the agents learn at once and
// exchange classifiers over a communications bus". A learner offers its best classifiers; a
// receiver merges each one it is handed into its own list by a declared rule. Here the learner's
// side: what is offered, and the merge on hand-made rule bases alike; the bus that carries them
// is a device (devices/bus.hpp).
#include "dqlcs/core/bba.hpp"
#include "dqlcs/core/classifier.hpp"

#include <cstdint>
#include <optional>
#include <vector>

namespace dqlcs {

/// How a receiver merges a classifier it is sent into the classifier of the same condition and
/// action in its own list (ours: Gaff's rule is not given in the thesis).
/// A bucket-brigade classifier's "better" is a higher strength, and "unvisited" one that has never
/// won a bid.
enum class MergeRule : std::uint8_t {
  replace_if_better, ///< take the sender's Q when it is lower (or ours is unvisited)
  average,           ///< Q := the mean of ours and the sender's (the sender's, when ours is unvisited)
  adopt_unvisited,   ///< take the sender's Q only for a classifier we have never updated
};
const char* merge_rule_name(MergeRule r);

/// A bucket-brigade module's classifier on the bus (§3.5): every condition with its tag, the
/// action and its tag, and the strength in place of a Q.
struct SharedBbaClassifier {
  std::vector<BbaCondition> conditions;
  Condition action;
  bool external = true;
  double strength = 0.0;
  std::uint64_t wins = 0; ///< the sender's bids won (not sent: for choosing the best)
};

/// One classifier on the bus, by module index: a QLCS module's (condition, action, q), or with
/// `bba` set a bucket-brigade module's (then condition, action and q are unused).
struct SharedClassifier {
  std::uint32_t module = 0;
  Condition condition;
  std::uint32_t action = 0;
  std::uint8_t action_bits = 0;
  double q = 0.0;           ///< the sender's Q-value (cost to go)
  std::uint64_t visits = 0; ///< the sender's updates of it (not sent: for choosing the best)
  std::optional<SharedBbaClassifier> bba;
  /// Its size serialised in a frame: 8 bits of module, 2 a condition position ('0', '1', '#'),
  /// the action bits and a 64-bit Q. A bucket-brigade classifier: 8 bits of module, 4 of the
  /// condition count, each condition's 2 tag bits and 2 a position, 2 an action position, 1 bit
  /// of action tag and a 64-bit strength.
  [[nodiscard]] std::uint32_t payload_bits() const;
};

/// What a merge did to the receiver's list.
enum class MergeOutcome : std::uint8_t {
  merged,   ///< a Q-value changed
  kept,     ///< the rule kept ours
  unmatched ///< no classifier of ours has that condition and action: nothing to merge into
};

/// A robot's count of what it shared and was sent.
struct SharingCounters {
  std::uint64_t offered = 0;   ///< classifiers it broadcast
  std::uint64_t received = 0;  ///< classifiers that reached it intact
  std::uint64_t merged = 0;    ///< of those, merged into its list (a Q changed)
  std::uint64_t kept = 0;      ///< of those, the merge rule kept its own
  std::uint64_t unmatched = 0; ///< of those, with no classifier of its to merge into
  SharingCounters& operator+=(const SharingCounters& o);
};

/// The `m` best classifiers of `rules` for module `module`: the lowest Q among those it has
/// updated at least once (an unvisited Q is its initial value, not knowledge), first on ties.
std::vector<SharedClassifier> best_classifiers(const RuleBase& rules, std::uint32_t module, std::uint32_t m);

/// Merges `c` into the classifier of `rules` with the same condition and action, by `rule`.
/// The receiver's visits are left as they are: a classifier merged into but never updated here
/// stays unvisited, so it is not offered on (no echo of a rule back over the bus).
MergeOutcome merge_classifier(RuleBase& rules, const SharedClassifier& c, MergeRule rule);

/// The `m` strongest classifiers of a bucket brigade's list for module `module` among those that
/// have won a bid (a strength never tested is its initial value), first on ties.
std::vector<SharedClassifier> best_classifiers(const BucketBrigade& economy, std::uint32_t module, std::uint32_t m);

/// Merges `c` (c.bba set) into the classifier of the list with the same conditions (tags
/// included), action and action tag, by `rule`; the change of strength goes to the economy's
/// books (BucketBrigade::receive_strength). Wins are left as they are, as visits are.
MergeOutcome merge_classifier(BucketBrigade& economy, const SharedClassifier& c, MergeRule rule);

/// The value `rule` merges to from `ours` and the sender's `theirs`: `fresh` when ours was never
/// learned (unvisited, never won), `theirs_better` when theirs is the better value.
double merged_value(MergeRule rule, double ours, double theirs, bool fresh, bool theirs_better);

/// A learner that takes part in the exchange (DqlcsAgent).
class ClassifierExchange {
public:
  /// Up to `m` best classifiers of each module that shares.
  [[nodiscard]] virtual std::vector<SharedClassifier> offer(std::uint32_t m) const = 0;
  virtual MergeOutcome take(const SharedClassifier& c, MergeRule rule) = 0;

protected:
  ~ClassifierExchange() = default;
};

} // namespace dqlcs
