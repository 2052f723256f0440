#include "dqlcs/core/sharing.hpp"

#include <catch2/catch.hpp>

using namespace dqlcs;

namespace {

/// Four exact 2-bit conditions with two actions each: Q = 10 × index, visits as given.
RuleBase hand_made(const std::vector<std::uint64_t>& visits) {
  RuleBase rb = RuleBase::enumerate_all(2, 1, 0.0);
  for (std::size_t i = 0; i < rb.size(); ++i) {
    rb[i].q = 10.0 * static_cast<double>(i);
    rb[i].visits = i < visits.size() ? visits[i] : 0;
  }
  return rb;
}

SharedClassifier sent(const RuleBase& rb, std::size_t i, double q) {
  SharedClassifier c{0, rb[i].condition, rb[i].action, rb.action_bits(), q, 1};
  return c;
}

} // namespace

TEST_CASE("sharing: a learner offers its m lowest-Q visited classifiers, first on ties", "[core]") {
  RuleBase rb = hand_made({0, 3, 1, 0, 2, 1, 0, 5});
  rb[4].q = 10.0; // ties with classifier 1 (Q 10): the earlier goes first
  const auto best = best_classifiers(rb, 2, 3);
  REQUIRE(best.size() == 3);
  CHECK(best[0].condition.bits == rb[1].condition.bits);
  CHECK(best[0].action == rb[1].action);
  CHECK(best[0].q == 10.0);
  CHECK(best[1].q == 10.0);
  CHECK(best[1].condition.bits == rb[4].condition.bits);
  CHECK(best[2].q == 20.0);
  CHECK(best[0].module == 2);
  CHECK(best[0].action_bits == 1);
  // Never an unvisited one (its Q is only the initial value), and at most as many as were visited.
  CHECK(best_classifiers(rb, 0, 100).size() == 5);
  CHECK(best_classifiers(hand_made({}), 0, 4).empty());
}

TEST_CASE("sharing: replace if better takes a lower Q, or any Q for an unvisited classifier", "[core]") {
  RuleBase rb = hand_made({1, 1, 0});
  CHECK(merge_classifier(rb, sent(rb, 1, 4.0), MergeRule::replace_if_better) == MergeOutcome::merged);
  CHECK(rb[1].q == 4.0);
  CHECK(merge_classifier(rb, sent(rb, 1, 7.0), MergeRule::replace_if_better) == MergeOutcome::kept);
  CHECK(rb[1].q == 4.0);
  CHECK(merge_classifier(rb, sent(rb, 2, 55.0), MergeRule::replace_if_better) == MergeOutcome::merged);
  CHECK(rb[2].q == 55.0);
  CHECK(rb[2].visits == 0); // merged into, not updated: it stays unvisited (and is not offered on)
}

TEST_CASE("sharing: average takes the mean of a visited classifier's Q and the sender's", "[core]") {
  RuleBase rb = hand_made({1, 1, 0});
  CHECK(merge_classifier(rb, sent(rb, 1, 30.0), MergeRule::average) == MergeOutcome::merged);
  CHECK(rb[1].q == 20.0);
  CHECK(merge_classifier(rb, sent(rb, 1, 20.0), MergeRule::average) == MergeOutcome::kept);
  CHECK(merge_classifier(rb, sent(rb, 2, 3.0), MergeRule::average) == MergeOutcome::merged);
  CHECK(rb[2].q == 3.0);
}

TEST_CASE("sharing: adopt unvisited leaves every classifier the receiver has updated", "[core]") {
  RuleBase rb = hand_made({1, 1, 0});
  CHECK(merge_classifier(rb, sent(rb, 1, 1.0), MergeRule::adopt_unvisited) == MergeOutcome::kept);
  CHECK(rb[1].q == 10.0);
  CHECK(merge_classifier(rb, sent(rb, 2, 1.0), MergeRule::adopt_unvisited) == MergeOutcome::merged);
  CHECK(rb[2].q == 1.0);
}

TEST_CASE("sharing: a classifier with no match in the receiver's list is unmatched and changes nothing", "[core]") {
  RuleBase rb = hand_made({1, 1});
  const RuleBase before = rb;
  SharedClassifier c = sent(rb, 0, 1.0);
  c.condition = Condition::parse("1#").value();
  CHECK(merge_classifier(rb, c, MergeRule::replace_if_better) == MergeOutcome::unmatched);
  for (std::size_t i = 0; i < rb.size(); ++i) CHECK(rb[i].q == before[i].q);
}
