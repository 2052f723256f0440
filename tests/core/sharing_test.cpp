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
  SharedClassifier c{0, rb[i].condition, rb[i].action, rb.action_bits(), q, 1, {}};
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

namespace {

/// Four bucket-brigade classifiers of 2-bit messages: strength 10 × (index + 1), wins as given;
/// the last two read the detectors' message only and read it twice.
BucketBrigade hand_made_economy(const std::vector<std::uint64_t>& wins) {
  std::vector<BbaClassifier> list;
  for (std::uint32_t i = 0; i < 4; ++i) {
    BbaClassifier c;
    const auto tag = i < 2 ? MessageTag::any : MessageTag::detector;
    c.conditions = {BbaCondition(Condition::exact(i, 2), tag)};
    if (i >= 2) c.conditions.push_back(BbaCondition(*Condition::parse("##"), tag));
    c.action = Condition::exact(3 - i, 2);
    c.external = i != 1;
    c.strength = 10.0 * (i + 1);
    c.wins = i < wins.size() ? wins[i] : 0;
    list.push_back(c);
  }
  return {2, list, BbaParams{}};
}

/// Classifier `i` of `e` as another robot sends it, with strength `s`.
SharedClassifier sent_bba(const BucketBrigade& e, std::size_t i, double s) {
  const BbaClassifier& c = e.classifiers()[i];
  SharedClassifier out;
  out.bba = SharedBbaClassifier{c.conditions, c.action, c.external, s, 1};
  return out;
}

} // namespace

TEST_CASE("sharing: a bucket brigade offers its m strongest classifiers that have won, first on ties", "[core]") {
  BucketBrigade e = hand_made_economy({1, 0, 2, 4});
  e.classifiers()[2].strength = 40.0; // ties with classifier 3: the earlier goes first
  const auto best = best_classifiers(e, 1, 2);
  REQUIRE(best.size() == 2);
  REQUIRE(best[0].bba);
  CHECK(best[0].module == 1);
  CHECK(best[0].bba->conditions == e.classifiers()[2].conditions);
  CHECK(best[0].bba->strength == 40.0);
  CHECK(best[1].bba->conditions == e.classifiers()[3].conditions);
  // Never one that has not won (its strength was never tested); at most those that have.
  CHECK(best_classifiers(e, 0, 10).size() == 3);
  CHECK(best_classifiers(hand_made_economy({}), 0, 4).empty());
  // Its frame: 8 module + 4 count + (2 + 4) a condition + 4 action + 1 tag + 64 strength.
  CHECK(best[0].payload_bits() == 8 + 4 + 2 * 6 + 4 + 1 + 64);
  CHECK(best_classifiers(e, 0, 10)[2].payload_bits() == 8 + 4 + 6 + 4 + 1 + 64);
}

TEST_CASE("sharing: bucket-brigade merges keep the economy's books balanced", "[core]") {
  BucketBrigade e = hand_made_economy({1, 1, 0, 1});
  const double start = e.total_strength();
  SECTION("replace if better takes a higher strength, or any for a classifier that never won") {
    CHECK(merge_classifier(e, sent_bba(e, 0, 25.0), MergeRule::replace_if_better) == MergeOutcome::merged);
    CHECK(e.classifiers()[0].strength == 25.0);
    CHECK(merge_classifier(e, sent_bba(e, 0, 5.0), MergeRule::replace_if_better) == MergeOutcome::kept);
    CHECK(merge_classifier(e, sent_bba(e, 2, 1.0), MergeRule::replace_if_better) == MergeOutcome::merged);
    CHECK(e.classifiers()[2].wins == 0); // merged into, never won here: not offered on
    CHECK(e.total_shared() == Approx(15.0 - 29.0));
  }
  SECTION("average") {
    CHECK(merge_classifier(e, sent_bba(e, 1, 40.0), MergeRule::average) == MergeOutcome::merged);
    CHECK(e.classifiers()[1].strength == 30.0);
    CHECK(e.total_shared() == Approx(10.0));
  }
  SECTION("adopt only what never won") {
    CHECK(merge_classifier(e, sent_bba(e, 3, 99.0), MergeRule::adopt_unvisited) == MergeOutcome::kept);
    CHECK(merge_classifier(e, sent_bba(e, 2, 99.0), MergeRule::adopt_unvisited) == MergeOutcome::merged);
    CHECK(e.total_shared() == Approx(69.0));
  }
  SECTION("a classifier matches only with the same conditions, tags, action and action tag") {
    SharedClassifier c = sent_bba(e, 0, 99.0);
    c.bba->external = false;
    CHECK(merge_classifier(e, c, MergeRule::replace_if_better) == MergeOutcome::unmatched);
    c = sent_bba(e, 0, 99.0);
    c.bba->conditions[0].reads = MessageTag::internal;
    CHECK(merge_classifier(e, c, MergeRule::replace_if_better) == MergeOutcome::unmatched);
    c = sent_bba(e, 2, 99.0);
    c.bba->conditions.pop_back();
    CHECK(merge_classifier(e, c, MergeRule::replace_if_better) == MergeOutcome::unmatched);
    CHECK(e.total_shared() == 0.0);
  }
  // The books: the list's strength changed by exactly what sharing brought in, and the ledger
  // carries it (a checkpoint restores it).
  CHECK(e.total_strength() == Approx(start + e.total_shared()));
  const auto g = e.ledger();
  CHECK(g.shared == e.total_shared());
  BucketBrigade again = hand_made_economy({});
  again.restore(e.classifiers(), g);
  CHECK(again.total_shared() == e.total_shared());
}
