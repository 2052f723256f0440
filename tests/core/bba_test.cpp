// Holland's LCS economy (§3.4–§3.8): one tick worked by hand, the bucket brigade's payment to a
// supplier and its support, pass-through, specificity, and the conservation of strength.
#include "dqlcs/core/bba.hpp"
#include "dqlcs/core/rng.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>

using namespace dqlcs;

namespace {

BbaClassifier rule(std::vector<const char*> conditions, const char* action, bool external, double strength) {
  BbaClassifier c;
  for (const char* cond : conditions) c.conditions.push_back(*BbaCondition::parse(cond));
  c.action = *Condition::parse(action);
  c.external = external;
  c.strength = strength;
  return c;
}

/// Draws handed out in order, as a roulette wheel would take them.
struct Draws {
  std::vector<double> values;
  std::size_t next = 0;
  double operator()() { return values.at(next++); }
};

} // namespace

TEST_CASE("bba: specificity is the specified condition bits over l times k (eq. 3.4)", "[core]") {
  CHECK(specificity(rule({"1#0#"}, "0000", true, 1)) == 0.5);
  CHECK(specificity(rule({"11##", "####"}, "0000", true, 1)) == 0.25);
  CHECK(specificity(rule({"####"}, "0000", true, 1)) == 0.0);
  CHECK(specificity(rule({"1010", "0101"}, "0000", true, 1)) == 1.0);
}

TEST_CASE("bba: one tick by hand: bids, the roulette draw, the taxes and the payment for the detectors' message",
          "[core]") {
  // 1010 on the board: 1### (P 1/4, S 10) bids 0.25 and 10## (P 1/2, S 20) bids 1.0; 0### is not
  // eligible. A draw of 0.5 lands at 0.625 of the wheel's 1.25: past the first bid, so 10## wins.
  const std::vector<BbaClassifier> rules{rule({"1###"}, "0#1#", true, 10), rule({"10##"}, "1111", true, 20),
                                         rule({"0###"}, "0000", false, 10)};
  const BbaParams p{.board_size = 1, .bid = 0.1, .head_tax = 0.01, .bid_tax = 0.02, .producer_tax = 0.05};
  BucketBrigade lcs(4, rules, p);
  Draws draws{{0.5}};
  const BbaTick t = lcs.tick(0b1010, std::ref(draws));
  CHECK(t.eligible == std::vector<std::uint32_t>{0, 1});
  REQUIRE(t.bids.size() == 2);
  CHECK(t.bids[0] == Approx(0.25));
  CHECK(t.bids[1] == Approx(1.0));
  CHECK(t.winners == std::vector<std::uint32_t>{1});
  CHECK(t.effector == std::vector<std::uint32_t>{0b1111});
  // Head tax 1% of everyone; bid tax 2% of the bidders; the winner's producer tax 5% for its one
  // win; it pays its bid of 1.0 for the detectors' message, which leaves the economy.
  const auto& s = lcs.classifiers();
  CHECK(s[0].strength == Approx(10 - 0.1 - 0.2));
  CHECK(s[1].strength == Approx(20 - 1.0 - 0.2 - 0.4 - 1.0));
  CHECK(s[2].strength == Approx(10 - 0.1));
  CHECK(lcs.total_taxes() == Approx(2.0));
  CHECK(lcs.total_paid_to_detectors() == Approx(1.0));
  CHECK(s[1].wins == 1);
  // The payoff goes to the one that posted the external message.
  const auto paid = lcs.payoff(5.0);
  REQUIRE(paid.size() == 1);
  CHECK(paid[0].classifier == 1);
  CHECK(s[1].strength == Approx(17.4 + 5.0));

  // The other draw: 0.1 lands inside the first bid. And with q = 2, both win, without
  // replacement, when one of them is internal; of two external ones only the first drawn, as
  // the effectors take one message a tick.
  BucketBrigade again(4, rules, p);
  Draws low{{0.1}};
  CHECK(again.tick(0b1010, std::ref(low)).winners == std::vector<std::uint32_t>{0});
  BbaParams two = p;
  two.board_size = 2;
  std::vector<BbaClassifier> one_internal = rules;
  one_internal[0].external = false;
  BucketBrigade both(4, one_internal, two);
  Draws d2{{0.5, 0.99}};
  CHECK(both.tick(0b1010, std::ref(d2)).winners == std::vector<std::uint32_t>{1, 0});
  BucketBrigade external(4, rules, two);
  Draws d1{{0.5}};
  CHECK(external.tick(0b1010, std::ref(d1)).winners == std::vector<std::uint32_t>{1});
  CHECK(d1.next == 1);
}

TEST_CASE("bba: a consumer pays its supplier its bid, with the supplier's winning bid as support, and '#' passes "
          "the message through",
          "[core]") {
  // a (1###) posts 0111 as an internal message; next tick z (0111) matches it: its support is a's
  // winning bid 0.25, so it bids 0.1 × 1 × 8 × 1.25 = 1.0, wins, and pays it all to a.
  const std::vector<BbaClassifier> rules{rule({"1###"}, "0111", false, 10), rule({"0111"}, "1#00", true, 8)};
  BucketBrigade lcs(4, rules, {.board_size = 1, .bid = 0.1});
  Draws draws{{0.3, 0.9}};
  const BbaTick t1 = lcs.tick(0b1010, std::ref(draws));
  CHECK(t1.winners == std::vector<std::uint32_t>{0});
  CHECK(t1.effector.empty());
  CHECK(lcs.board() == std::vector<BbaMessage>{{0b0111, 1}});
  CHECK(lcs.classifiers()[0].strength == Approx(9.75));
  const BbaTick t2 = lcs.tick(0b1010, std::ref(draws));
  REQUIRE(t2.bids.size() == 2);
  CHECK(t2.bids[0] == Approx(0.1 * 0.25 * 9.75)); // a again, on the detectors' message: no support
  CHECK(t2.bids[1] == Approx(1.0));
  CHECK(t2.winners == std::vector<std::uint32_t>{1});
  CHECK(t2.effector == std::vector<std::uint32_t>{0b1100}); // 1#00 with the 1 of 0111 passed through
  CHECK(lcs.classifiers()[0].strength == Approx(10.75));
  CHECK(lcs.classifiers()[1].strength == Approx(7.0));
  CHECK(lcs.board().empty());
  lcs.end_trial();
  CHECK(lcs.board().empty());
}

TEST_CASE("bba: over a long run with rule discovery, strength changes by the payoff minus the taxes minus the "
          "detectors' share, plus births, minus deaths, and only winners pay",
          "[core]") {
  RngStream rng(11, "bba.test");
  std::vector<BbaClassifier> rules;
  const auto symbol = [&] { return "01#"[rng.uniform_int(0, 2)]; };
  for (int i = 0; i < 40; ++i) {
    std::string c1(5, '#'), c2(5, '#'), a(5, '#');
    for (auto* s : {&c1, &c2, &a})
      for (char& ch : *s) ch = symbol();
    std::vector<std::string> conds{c1};
    if (i % 3 == 0) conds.push_back(c2);
    BbaClassifier r;
    for (const auto& c : conds) r.conditions.push_back(*Condition::parse(c));
    r.action = *Condition::parse(a);
    r.external = i % 2 == 0;
    r.strength = 5.0 + static_cast<double>(i);
    rules.push_back(r);
  }
  BbaParams p{.board_size = 3, .bid = 0.2, .head_tax = 0.005, .bid_tax = 0.01, .producer_tax = 0.002};
  // Rule discovery on, in a list of at most 44: births and deaths enter the balance too.
  p.discovery.capacity = 44;
  p.cover = true;
  p.discovery.ga_period = 25;
  p.discovery.mutation = 0.05;
  BucketBrigade lcs(5, rules, p);
  double start = 0.0, changes = 0.0;
  for (const auto& r : rules) start += r.strength;
  for (int k = 0; k < 3000; ++k) {
    const BbaTick t = lcs.tick(static_cast<std::uint32_t>(rng.uniform_int(0, 31)), [&] { return rng.uniform01(); });
    for (const auto& a : t.accounts) {
      changes += a.after - a.before;
      if (a.bid_paid > 0.0) CHECK(std::find(t.winners.begin(), t.winners.end(), a.classifier) != t.winners.end());
      CHECK(a.after >= 0.0);
    }
    for (const auto& a : lcs.payoff(rng.uniform_real(-2.0, 3.0))) changes += a.after - a.before;
    if (k % 50 == 49) lcs.end_trial();
  }
  double end = 0.0;
  for (const auto& r : lcs.classifiers()) end += r.strength;
  const double expected =
      lcs.total_payoff() - lcs.total_taxes() - lcs.total_paid_to_detectors() + lcs.total_born() - lcs.total_died();
  CHECK(lcs.classifiers().size() == 44);
  CHECK(lcs.total_died() > 0.0);
  CHECK(end - start == Approx(expected).epsilon(1e-9));
  CHECK(end - start == Approx(changes + lcs.total_born() - lcs.total_died()).epsilon(1e-9)); // the accounts add up
  CHECK(lcs.total_taxes() > 0.0);
}

TEST_CASE("bba: the cover detector makes a matching rule from the draws when nothing matches the message", "[core]") {
  BbaParams p{.board_size = 1, .bid = 0.1};
  p.cover = true;
  BucketBrigade lcs(4, {rule({"0###"}, "0000", true, 10)}, p);
  // Condition bits of 1010 from the left: '#' where the draw is below 1/3; action bits: 0 below 1/2.
  Draws draws{{0.9, 0.1, 0.9, 0.9, 0.2, 0.7, 0.7, 0.2, 0.5}};
  const BbaTick t = lcs.tick(0b1010, std::ref(draws));
  REQUIRE(t.births.size() == 1);
  CHECK(t.births[0].by == BbaBirth::By::cover_detector);
  CHECK(t.births[0].classifier == 1);
  CHECK_FALSE(t.births[0].died);
  const auto& born = lcs.classifiers()[1];
  CHECK(born.conditions[0].to_string() == "1#10");
  CHECK(born.action.to_string() == "0110");
  CHECK(born.external);
  CHECK(t.winners == std::vector<std::uint32_t>{1});
  CHECK(t.effector == std::vector<std::uint32_t>{0b0110});
  CHECK(lcs.total_born() == 10.0);
  CHECK(draws.next == draws.values.size());
}

TEST_CASE("bba: when every bid is 0 the wheel picks uniformly on the same draw, not the first in the list", "[core]") {
  // Three eligible classifiers, all of strength 0 (as every strength ends when every payoff is
  // negative): their bids are 0, and the draw u picks the floor(3u)-th.
  const std::vector<BbaClassifier> rules{rule({"1###"}, "0000", true, 0), rule({"1###"}, "0001", true, 0),
                                         rule({"1###"}, "0010", true, 0)};
  const BbaParams p{.board_size = 1, .bid = 0.1};
  for (const auto& [u, winner] : std::vector<std::pair<double, std::uint32_t>>{{0.0, 0}, {0.4, 1}, {0.99, 2}}) {
    BucketBrigade lcs(4, rules, p);
    Draws draws{{u}};
    const BbaTick t = lcs.tick(0b1010, std::ref(draws));
    CHECK(t.bids == std::vector<double>{0.0, 0.0, 0.0});
    CHECK(t.winners == std::vector<std::uint32_t>{winner});
    CHECK(draws.next == 1);
  }
  // A bid above 0 keeps the wheel proportional: the zero bids never win while it is on the wheel.
  std::vector<BbaClassifier> one = rules;
  one[2].strength = 10;
  BucketBrigade lcs(4, one, p);
  Draws draws{{0.0}};
  CHECK(lcs.tick(0b1010, std::ref(draws)).winners == std::vector<std::uint32_t>{2});
}

TEST_CASE("bba: the cover effector answers a board only internal actions match; at capacity a birth replaces the "
          "weakest",
          "[core]") {
  BbaParams p{.board_size = 1, .bid = 0.1};
  p.cover = true;
  BucketBrigade lcs(4, {rule({"1###"}, "0000", false, 10)}, p);
  Draws draws{{0.7, 0.2, 0.7, 0.2, 0.99}}; // the action's bits, then the wheel: 0.25 vs 1.0
  const BbaTick t = lcs.tick(0b1010, std::ref(draws));
  REQUIRE(t.births.size() == 1);
  CHECK(t.births[0].by == BbaBirth::By::cover_effector);
  CHECK(lcs.classifiers()[1].conditions[0].to_string() == "1010"); // the message itself
  CHECK(lcs.classifiers()[1].action.to_string() == "1010");
  CHECK(t.eligible == std::vector<std::uint32_t>{0, 1});
  CHECK(t.winners == std::vector<std::uint32_t>{1});

  p.discovery.capacity = 2;
  p.discovery.cover_hash = 0.0; // no draws for the condition
  BucketBrigade full(4, {rule({"0###"}, "0000", true, 5), rule({"01##"}, "0000", true, 3)}, p);
  Draws d2{{0.2, 0.2, 0.2, 0.2, 0.5}};
  const BbaTick t2 = full.tick(0b1010, std::ref(d2));
  REQUIRE(t2.births.size() == 1);
  CHECK(t2.births[0].classifier == 1);
  REQUIRE(t2.births[0].died);
  CHECK(t2.births[0].died->strength == 3.0);
  CHECK(full.classifiers().size() == 2);
  CHECK(full.classifiers()[1].conditions[0].to_string() == "1010");
  CHECK(full.total_died() == 3.0);
}

TEST_CASE("bba: the genetic step: parents by strength, crossover at the drawn point, mutation, the weakest "
          "replaced",
          "[core]") {
  BbaParams p{.board_size = 1, .bid = 0.1};
  p.discovery.capacity = 4;
  p.discovery.mutation = 0.2;
  BucketBrigade lcs(4,
                    {rule({"11##"}, "0000", true, 6), rule({"00##"}, "1111", true, 3),
                     rule({"####"}, "####", true, 0.5), rule({"1010"}, "0101", true, 0.5)},
                    p);
  // Parents: 0.1 of the wheel's 10 is in X (6); then 0.5 of the others' 4 is in Y (3). Crossed
  // (0.2 < 1) at 1 + floor(0.5 × 7) = 4: the actions swap. The first symbol of the first child
  // mutates (0.1 < 0.2), to the second of the others of '1': '#'. Nothing else mutates.
  std::vector<double> v{0.1, 0.5, 0.2, 0.5, 0.1, 0.7};
  v.insert(v.end(), 15, 0.9);
  Draws draws{v};
  const auto births = lcs.genetic_step(std::ref(draws));
  CHECK(draws.next == v.size());
  REQUIRE(births.size() == 2);
  CHECK(births[0].classifier == 2); // the weakest, first on ties
  CHECK(births[1].classifier == 3);
  const auto& c = lcs.classifiers();
  CHECK(c[2].conditions[0].to_string() == "#1##");
  CHECK(c[2].action.to_string() == "1111");
  CHECK(c[3].conditions[0].to_string() == "00##");
  CHECK(c[3].action.to_string() == "0000");
  CHECK(c[2].strength == 4.5);
  CHECK(c[3].strength == 4.5);
  CHECK(c[0].conditions[0].to_string() == "11##"); // the parents stay
  CHECK(lcs.total_born() == 9.0);
  CHECK(lcs.total_died() == 1.0);
}

TEST_CASE("bba: the genetic step draws parents uniformly when every strength is 0", "[core]") {
  BbaParams p{.board_size = 1, .bid = 0.1};
  p.discovery.capacity = 6;
  p.discovery.crossover = 0.0;
  p.discovery.mutation = 0.0;
  BucketBrigade lcs(4,
                    {rule({"11##"}, "0000", true, 0), rule({"00##"}, "1111", true, 0), rule({"1010"}, "0011", true, 0),
                     rule({"0101"}, "1100", true, 0)},
                    p);
  // The first parent: 0.6 of four is the third; the second, 0.9 of the other three, the fourth.
  std::vector<double> v{0.6, 0.9};
  v.insert(v.end(), 17, 0.5); // the crossover's draw, then one a symbol: no change
  Draws draws{v};
  const auto births = lcs.genetic_step(std::ref(draws));
  REQUIRE(births.size() == 2);
  const auto& c = lcs.classifiers();
  REQUIRE(c.size() == 6); // below capacity, the list grows
  CHECK(c[4].conditions[0].to_string() == "1010");
  CHECK(c[4].action.to_string() == "0011");
  CHECK(c[5].conditions[0].to_string() == "0101");
  CHECK(c[5].action.to_string() == "1100");
}

TEST_CASE("bba: rules whose conditions or action differ from the message length are refused (§3.6.2)", "[core]") {
  CHECK_THROWS(BucketBrigade(4, {rule({"1###"}, "011", true, 1)}, {}));
  CHECK_THROWS(BucketBrigade(4, {rule({"1###", "11"}, "0111", true, 1)}, {}));
  CHECK_THROWS(BucketBrigade(4, {rule({"1###"}, "0111", true, 1)}, {.board_size = 1, .bid = 1.5}));
}

TEST_CASE("bba: with environment suppliers, the next tick's winner pays the classifier whose external message "
          "changed the world",
          "[core]") {
  // Two one-step rules, both external; x (1###, S 10) wins tick 1 and posts to the effectors. In
  // tick 2, y (0###, S 20) wins on the detectors' next message and pays its bid, 0.1 × 0.25 × 20
  // = 0.5, to x: the chain runs through the world (§3.6.2). Without environment suppliers, to no one.
  const std::vector<BbaClassifier> rules{rule({"1###"}, "0001", true, 10), rule({"0###"}, "0010", true, 20)};
  for (const bool through_world : {true, false}) {
    BucketBrigade lcs(4, rules, {.board_size = 1, .bid = 0.1, .environment_suppliers = through_world});
    Draws draws{{0.5, 0.5}};
    CHECK(lcs.tick(0b1000, std::ref(draws)).winners == std::vector<std::uint32_t>{0});
    CHECK(lcs.classifiers()[0].strength == Approx(9.75)); // the first tick's bid leaves the economy
    const BbaTick t = lcs.tick(0b0100, std::ref(draws));
    CHECK(t.winners == std::vector<std::uint32_t>{1});
    CHECK(lcs.classifiers()[1].strength == Approx(19.5));
    CHECK(lcs.classifiers()[0].strength == Approx(through_world ? 10.25 : 9.75));
    CHECK(lcs.total_paid_to_detectors() == Approx(through_world ? 0.25 : 0.75));
    // A withdrawn message (not executed) supplies nothing and earns no payoff.
    lcs.withdraw_external();
    CHECK(lcs.payoff(100.0).empty());
  }
}

TEST_CASE("bba: a condition's tag says which messages it reads, and the text keeps it", "[core]") {
  const auto any = *BbaCondition::parse("0#1");
  const auto detector = *BbaCondition::parse("d:0#1");
  const auto internal = *BbaCondition::parse("i:0#1");
  CHECK(any.reads == MessageTag::any);
  CHECK(detector.reads == MessageTag::detector);
  CHECK(internal.reads == MessageTag::internal);
  for (const auto& c : {any, detector, internal}) CHECK(*BbaCondition::parse(c.tagged()) == c);
  CHECK(detector.tagged() == "d:0#1");
  CHECK(any.reads_message(0b001, true));
  CHECK(any.reads_message(0b011, false));
  CHECK(detector.reads_message(0b001, true));
  CHECK_FALSE(detector.reads_message(0b001, false));
  CHECK(internal.reads_message(0b001, false));
  CHECK_FALSE(internal.reads_message(0b001, true));
  CHECK_FALSE(internal.reads_message(0b100, false));
  CHECK_FALSE(BbaCondition::parse("x:01"));
  CHECK_FALSE(BbaCondition::parse("d:"));
  CHECK_FALSE(BbaCondition::parse("d:0a"));
  // The tag is not a specified position (eq. 3.4 counts the pattern's).
  CHECK(specificity(rule({"d:1#0", "i:111"}, "000", true, 1)) == Approx(5.0 / 6.0));
}

TEST_CASE("bba: the triggered chaining operator couples a profitable classifier to the one active before it, once "
          "(§3.7.3)",
          "[core]") {
  // A (d:000 -> 001) then B (d:001 -> 010), both external, at strength 10 and one-step exact; a
  // board of two, so that an internal message can be posted beside the effectors' one.
  BbaParams p{.board_size = 2, .bid = 0.1};
  p.chaining = 1.0; // fires whenever triggered: no draws of its own
  BucketBrigade lcs(3, {rule({"d:000"}, "001", true, 10), rule({"d:001"}, "010", true, 10)}, p);
  Draws draws{{0.5, 0.5, 0.5, 0.5, 0.5}};
  CHECK(lcs.tick(0b000, std::ref(draws)).winners == std::vector<std::uint32_t>{0}); // A bids 1, to the detectors
  lcs.payoff(0.5);
  // B wins and pays A its bid 1 through the world: A's post made 0.5 + 1 > 1, but nothing was active before A.
  BbaTick t = lcs.tick(0b001, std::ref(draws));
  CHECK(t.winners == std::vector<std::uint32_t>{1});
  CHECK(t.births.empty());
  lcs.payoff(5.0); // B: 9 + 5 = 14
  // Nothing is eligible on 010; B's post made 5 > 1, and A was active before B, not coupled to it:
  // C1' = d:000 posting the internal message 000, C2' = d:001 and i:000, posting B's 010.
  t = lcs.tick(0b010, std::ref(draws));
  CHECK(t.winners.empty());
  REQUIRE(t.births.size() == 2);
  CHECK(t.births[0].by == BbaBirth::By::chaining);
  CHECK(t.births[0].classifier == 2);
  CHECK(t.births[1].classifier == 3);
  const auto& list = lcs.classifiers();
  REQUIRE(list.size() == 4);
  CHECK(list[2].conditions == std::vector<BbaCondition>{*BbaCondition::parse("d:000")});
  CHECK(list[2].action.to_string() == "000");
  CHECK_FALSE(list[2].external);
  CHECK(list[2].strength == Approx(10.5)); // A's: 10 − 1 + 0.5 + 1
  CHECK(list[3].conditions == std::vector<BbaCondition>{*BbaCondition::parse("d:001"), *BbaCondition::parse("i:000")});
  CHECK(list[3].action.to_string() == "010");
  CHECK(list[3].external);
  CHECK(list[3].strength == Approx(14.0)); // B's
  CHECK(lcs.ledger().births[3] == 2);
  // The chain at work. On 000, A takes the effectors' slot (drawn among the external ones) and C1'
  // the other (among the internal ones), posting 000; each bids 1.05. On 001, A's d:000 does not
  // read that internal message; B bids 1.4, and C2', reading both messages, 0.1 × 1 × 14 × (1 +
  // 1.05) with C1''s winning bid as support; the draw 0.5 falls in C2''s share. It pays half to
  // C1', half to A, whose external message supplied the detectors' one.
  t = lcs.tick(0b000, std::ref(draws));
  CHECK(t.winners == std::vector<std::uint32_t>{0, 2});
  CHECK(t.effector == std::vector<std::uint32_t>{0b001});
  CHECK(lcs.board() == std::vector<BbaMessage>{{0b000, 3}});
  t = lcs.tick(0b001, std::ref(draws));
  CHECK(t.eligible == std::vector<std::uint32_t>{1, 3});
  REQUIRE(t.bids.size() == 2);
  CHECK(t.bids[0] == Approx(1.4));
  CHECK(t.bids[1] == Approx(2.87));
  CHECK(t.winners == std::vector<std::uint32_t>{3});
  CHECK(t.effector == std::vector<std::uint32_t>{0b010});
  CHECK(list[2].strength == Approx(10.5 - 1.05 + 2.87 / 2));
  CHECK(list[0].strength == Approx(10.5 - 1.05 + 2.87 / 2));
  lcs.payoff(5.0);
  // C2' made a profit; of those active before it, C1' is coupled to it, and A and C2''s
  // conditions (less the internal one) and action are a pair already: no pair.
  CHECK(lcs.tick(0b010, std::ref(draws)).births.empty());
  CHECK(lcs.classifiers().size() == 4);
  CHECK(draws.next == draws.values.size());
}

TEST_CASE("bba: the chaining operator's uncoupled control copies C2 without the condition that reads C1''s message",
          "[core]") {
  BbaParams p{.board_size = 2, .bid = 0.1};
  p.chaining = 1.0;
  p.chaining_couples = false;
  BucketBrigade lcs(3, {rule({"d:000"}, "001", true, 10), rule({"d:001"}, "010", true, 10)}, p);
  Draws draws{{0.5, 0.5, 0.5, 0.5, 0.5}};
  const auto a_then_b = [&] {
    lcs.tick(0b000, std::ref(draws));
    lcs.payoff(0.5);
    lcs.tick(0b001, std::ref(draws));
    lcs.payoff(5.0);
    return lcs.tick(0b010, std::ref(draws));
  };
  REQUIRE(a_then_b().births.size() == 2);
  const auto& list = lcs.classifiers();
  REQUIRE(list.size() == 4);
  CHECK_FALSE(list[2].external);
  CHECK(list[2].action.to_string() == "000");
  CHECK(list[3].conditions == list[1].conditions); // a plain copy of B: d:001
  CHECK(list[3].action == list[1].action);
  // A and B once more (C1' takes the internal slot on 000; on 001 B or its copy posts): the same
  // two make no second pair.
  draws.values.insert(draws.values.end(), {0.5, 0.5, 0.1});
  CHECK(a_then_b().births.empty());
  CHECK(lcs.classifiers().size() == 4);
}

TEST_CASE("bba: the chaining operator takes one draw a trigger below rate 1, and is off at 0", "[core]") {
  const std::vector<BbaClassifier> rules{rule({"d:000"}, "001", true, 10), rule({"d:001"}, "010", true, 10)};
  for (const double rate : {0.0, 0.5}) {
    for (const double d : {0.7, 0.3}) {
      BbaParams p{.board_size = 2, .bid = 0.1};
      p.chaining = rate;
      BucketBrigade lcs(3, rules, p);
      Draws draws{{0.5, 0.5}};
      lcs.tick(0b000, std::ref(draws));
      lcs.tick(0b001, std::ref(draws));
      lcs.payoff(5.0);
      if (rate > 0.0) draws.values.push_back(d);
      const BbaTick t = lcs.tick(0b010, std::ref(draws));
      CHECK(draws.next == draws.values.size());
      CHECK(t.births.size() == (rate > 0.0 && d < rate ? 2U : 0U));
    }
  }
}

TEST_CASE("bba: a frozen economy posts its highest bid, first on ties, and changes no strength", "[core]") {
  const std::vector<BbaClassifier> rules{rule({"1###"}, "0001", true, 10), rule({"10##"}, "0010", true, 10),
                                         rule({"10##"}, "0011", true, 10)};
  BucketBrigade lcs(4, rules, {.board_size = 1, .bid = 0.1, .head_tax = 0.1, .learning = false});
  const auto never = [] { return 0.0; }; // a frozen tick takes no draw from the wheel
  for (int k = 0; k < 3; ++k) {
    const BbaTick t = lcs.tick(0b1010, never);
    CHECK(t.winners == std::vector<std::uint32_t>{1}); // 10## outbids 1###; of the two, the first
    CHECK(t.accounts.empty());
    CHECK(lcs.payoff(50.0).empty());
  }
  for (const auto& c : lcs.classifiers()) CHECK(c.strength == 10.0);
}

TEST_CASE("bba: the ledger and the list come back from a checkpoint as they were", "[core]") {
  RngStream rng(5, "bba.ledger");
  const std::vector<BbaClassifier> rules{rule({"1###"}, "0001", true, 10), rule({"0###"}, "0010", true, 20)};
  BbaParams p{.board_size = 1, .bid = 0.1, .head_tax = 0.01};
  p.discovery.ga_period = 7;
  p.discovery.capacity = 4;
  BucketBrigade a(4, rules, p);
  const auto draw = [&] { return rng.uniform01(); };
  for (int k = 0; k < 20; ++k) {
    a.tick(static_cast<std::uint32_t>(k % 16), draw);
    a.payoff(1.0);
  }
  a.end_trial();
  BucketBrigade b(4, rules, p);
  b.restore(a.classifiers(), a.ledger());
  CHECK(b.ledger() == a.ledger());
  CHECK(a.ledger().start == 30.0);
  CHECK(a.ledger().births[2] == 4); // two genetic steps (ticks 7 and 14), two offspring each
  RngStream copy = rng;
  const auto again = [&] { return copy.uniform01(); };
  for (int k = 0; k < 10; ++k) {
    a.tick(static_cast<std::uint32_t>(k), draw);
    b.tick(static_cast<std::uint32_t>(k), again);
  }
  CHECK(b.ledger() == a.ledger());
  CHECK(b.total_strength() == a.total_strength());
  // A warm start (no ledger) begins fresh books on the list it is given.
  BucketBrigade c(4, rules, p);
  c.restore(a.classifiers(), std::nullopt);
  CHECK(c.ledger().ticks == 0);
  CHECK(c.ledger().start == a.total_strength());
}
