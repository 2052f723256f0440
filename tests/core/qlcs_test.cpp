#include "dqlcs/core/qlcs.hpp"

#include <catch2/catch.hpp>

#include <set>

using namespace dqlcs;

namespace {
Qlcs make(double alpha, double gamma, double epsilon) {
  return Qlcs("m", RuleBase::enumerate_all(2, 2, 0.0), QlcsParams{alpha, gamma, epsilon, 0.0, true}, RngStream(3, "m"));
}
} // namespace

TEST_CASE("qlcs: the update is (1-a)Q + a(c + g min Q(next)) - checked by hand", "[core]") {
  Qlcs q = make(0.5, 0.9, 0.1);
  // State 01 holds rules 4..7; give them Q-values 8, 4, 6, 5 so V(01) = 4.
  q.rules()[4].q = 8;
  q.rules()[5].q = 4;
  q.rules()[6].q = 6;
  q.rules()[7].q = 5;
  q.rules()[0].q = 2;
  const QUpdate u = q.update(0, 10.0, 0b01);
  CHECK(u.next_value == 4.0);
  CHECK(u.q_before == 2.0);
  CHECK(u.q_after == Approx(0.5 * 2 + 0.5 * (10 + 0.9 * 4)).epsilon(0));
  CHECK(u.q_after == 7.8);
  CHECK(q.rules()[0].q == 7.8);
  CHECK(q.rules()[0].visits == 1);
}

TEST_CASE("qlcs: a terminal update uses V(next) = 0", "[core]") {
  Qlcs q = make(0.25, 0.9, 0.1);
  q.rules()[3].q = 40.0;
  const QUpdate u = q.update(3, 10.0, std::nullopt);
  CHECK(u.next_value == 0.0);
  CHECK(u.q_after == 0.75 * 40.0 + 0.25 * 10.0);
}

TEST_CASE("qlcs: Q never falls below zero", "[core]") {
  Qlcs q = make(1.0, 0.0, 0.1);
  q.rules()[2].q = 5.0;
  CHECK(q.update(2, -100.0, std::nullopt).q_after == 0.0);
}

TEST_CASE("qlcs: with learning off an update reports but changes nothing", "[core]") {
  Qlcs q = make(0.5, 0.9, 0.1);
  q.set_learning(false);
  const QUpdate u = q.update(1, 10.0, std::nullopt);
  CHECK(u.q_before == 0.0);
  CHECK(u.q_after == 0.0);
  CHECK(q.rules()[1].visits == 0);
}

TEST_CASE("qlcs: greedy selection picks the lowest Q and breaks ties at random", "[core]") {
  Qlcs q = make(0.5, 0.9, 0.0);
  q.rules()[8].q = 3;
  q.rules()[9].q = 1;
  q.rules()[10].q = 1;
  q.rules()[11].q = 2;
  std::set<std::uint32_t> chosen;
  for (int i = 0; i < 200; ++i) chosen.insert(q.select(0b10));
  CHECK(chosen == std::set<std::uint32_t>{9, 10});
}

TEST_CASE("qlcs: epsilon 1 picks every eligible rule - near uniformly", "[core]") {
  Qlcs q = make(0.5, 0.9, 1.0);
  q.rules()[12].q = 100;
  std::array<int, 4> counts{};
  for (int i = 0; i < 4000; ++i) ++counts[q.select(0b11) - 12];
  for (const int c : counts) CHECK(std::abs(c - 1000) < 150);
}

TEST_CASE("qlcs: epsilon 0.1 explores about one time in ten (times 3/4 off the best)", "[core]") {
  Qlcs q = make(0.5, 0.9, 0.1);
  for (std::uint32_t i = 0; i < 4; ++i) q.rules()[i].q = i == 2 ? 0.0 : 10.0;
  int off_best = 0;
  for (int i = 0; i < 20000; ++i) off_best += q.select(0) != 2;
  CHECK(std::abs(off_best - 1500) < 200);
}

TEST_CASE("qlcs: the same seed gives the same selections", "[core]") {
  Qlcs a = make(0.5, 0.9, 0.5);
  Qlcs b = make(0.5, 0.9, 0.5);
  for (int i = 0; i < 100; ++i)
    CHECK(a.select(static_cast<std::uint32_t>(i % 4)) == b.select(static_cast<std::uint32_t>(i % 4)));
}

TEST_CASE("qlcs: first-on-ties takes the first of the lowest in classifier order", "[core]") {
  Qlcs q = make(0.5, 0.9, 0.0);
  q.set_ties(TieBreak::first);
  q.rules()[4].q = 3; // state 01: rules 4..7 with Q 3, 1, 1, 2: the first of the lowest is rule 5
  q.rules()[5].q = 1;
  q.rules()[6].q = 1;
  q.rules()[7].q = 2;
  for (int i = 0; i < 20; ++i) CHECK(q.select(0b01) == 5);
}

TEST_CASE("qlcs: fixed-random ties draw once per condition, the same in any order, off the module's stream", "[core]") {
  // 3-bit conditions, 2-bit actions, every Q equal: each state's four rules tie.
  auto fresh = [] {
    Qlcs q("m", RuleBase::enumerate_all(3, 2, 0.0), QlcsParams{0.5, 0.9, 0.0, 0.0, false}, RngStream(3, "m"));
    q.set_ties(TieBreak::fixed_random, 42);
    return q;
  };
  Qlcs a = fresh();
  const RngStream::State before = a.rng().state();
  std::vector<std::uint32_t> forward;
  for (std::uint32_t s = 0; s < 8; ++s) forward.push_back(a.select(s));
  // The draws are pinned: the same with any compiler and standard library.
  CHECK(forward == std::vector<std::uint32_t>{3, 5, 11, 13, 19, 20, 27, 31});
  for (std::uint32_t s = 0; s < 8; ++s) CHECK(forward[s] / 4 == s); // a rule of that state
  Qlcs b = fresh();
  for (std::uint32_t s = 8; s-- > 0;) CHECK(b.select(s) == forward[s]); // backwards: the same
  for (int k = 0; k < 5; ++k) CHECK(a.select(6) == forward[6]);         // again and again: the same
  // Only the ε draw touches the module's stream: one Bernoulli per selection, no index.
  Qlcs c = fresh();
  RngStream expect = RngStream::from_state(before.words);
  c.select(0);
  expect.bernoulli(0.0);
  CHECK(c.rng().state() == expect.state());
  // Another seed, other picks.
  Qlcs d = fresh();
  d.set_ties(TieBreak::fixed_random, 43);
  std::size_t same = 0;
  for (std::uint32_t s = 0; s < 8; ++s) same += d.select(s) == forward[s];
  CHECK(same < 8);
}

TEST_CASE("qlcs: unused-string ties give each never-updated condition an output string of its own", "[core]") {
  // 2-bit conditions, 2-bit actions. Conditions 00 and 01 were updated, their best rules emit 10
  // and 00; 10 and 11 were never updated: they get the unused strings 01 and 11, in that order.
  Qlcs q("m", RuleBase::enumerate_all(2, 2, 5.0), QlcsParams{0.5, 0.9, 0.0, 5.0, false}, RngStream(1, "m"));
  q.rules()[0b00 * 4 + 0b10].q = 1.0;
  q.rules()[0b00 * 4 + 0b10].visits = 3;
  q.rules()[0b01 * 4 + 0b11].visits = 1; // updated, but Q still 5: its best is the first, 00
  q.set_ties(TieBreak::unused_string);
  CHECK(q.rules()[q.select(0b00)].action == 0b10);
  CHECK(q.rules()[q.select(0b01)].action == 0b00);
  CHECK(q.rules()[q.select(0b10)].action == 0b01);
  CHECK(q.rules()[q.select(0b11)].action == 0b11);
  // With three strings in use only one is left: the first never-updated condition gets it, the
  // next falls back to first on ties.
  q.rules()[0b01 * 4 + 0b01].q = 0.5;
  q.rules()[0b00 * 4 + 0b11].q = 0.5; // condition 00's best is now 11
  q.set_ties(TieBreak::unused_string);
  // In use: 11 (condition 00), 01 (condition 01). Left: 00, 10.
  CHECK(q.rules()[q.select(0b10)].action == 0b00);
  CHECK(q.rules()[q.select(0b11)].action == 0b10);
  q.rules()[0b10 * 4 + 0b10].visits = 1; // condition 10 updated too (best: 00 at Q 5): in use 11, 01, 00
  q.set_ties(TieBreak::unused_string);
  CHECK(q.rules()[q.select(0b11)].action == 0b10);
  q.rules()[0b10 * 4 + 0b10].q = 0.1; // condition 10's best is 10: every string in use, 11 takes the first
  q.set_ties(TieBreak::unused_string);
  CHECK(q.rules()[q.select(0b11)].action == 0b00);
}

TEST_CASE("qlcs: structural credit moves the close classifiers of the same action by w·α toward the target", "[core]") {
  // 3-bit conditions, 2-bit actions. Update 000 → action 0 with cost 1, terminal: Q 0 → 0.5.
  // With w = 0.5 and distance 1, the same action at 001, 010 and 100 moves 0.5 × 0.5 of the way:
  // 0.25; 011 (two positions off) and the other actions stay at 0; visits count only the update.
  QlcsParams p{0.5, 0.9, 0.0, 0.0, true};
  p.structural_weight = 0.5;
  p.structural_distance = 1;
  Qlcs q("m", RuleBase::enumerate_all(3, 2, 0.0), p, RngStream(3, "m"));
  const auto index = [](std::uint32_t state, std::uint32_t action) { return state * 4 + action; };
  q.update(index(0b000, 0), 1.0, std::nullopt);
  CHECK(q.rules()[index(0b000, 0)].q == 0.5);
  for (const std::uint32_t s : {0b001U, 0b010U, 0b100U}) {
    CHECK(q.rules()[index(s, 0)].q == 0.25);
    CHECK(q.rules()[index(s, 0)].visits == 0);
    CHECK(q.rules()[index(s, 1)].q == 0.0);
  }
  CHECK(q.rules()[index(0b011, 0)].q == 0.0);
  CHECK(q.rules()[index(0b111, 0)].q == 0.0);

  p.structural_distance = 2;
  Qlcs wide("m", RuleBase::enumerate_all(3, 2, 0.0), p, RngStream(3, "m"));
  wide.update(index(0b000, 0), 1.0, std::nullopt);
  CHECK(wide.rules()[index(0b011, 0)].q == 0.25);
  CHECK(wide.rules()[index(0b111, 0)].q == 0.0);

  // A '#' differs from a bit: "0#1" is 1 from "001" and 2 from "000".
  CHECK(symbol_distance(*Condition::parse("0#1"), *Condition::parse("001")) == 1);
  CHECK(symbol_distance(*Condition::parse("0#1"), *Condition::parse("000")) == 2);
  CHECK(symbol_distance(*Condition::parse("0#1"), *Condition::parse("0#1")) == 0);
}

namespace {
Classifier rule(const char* condition, std::uint32_t action, double q, std::uint64_t visits) {
  return Classifier{*Condition::parse(condition), action, q, visits};
}
QlcsParams discovering(std::uint32_t capacity, double cover_hash, std::uint32_t ga_period) {
  QlcsParams p{0.5, 0.9, 0.0, 0.0, true};
  p.discovery.capacity = capacity;
  p.discovery.cover_hash = cover_hash;
  p.discovery.ga_period = ga_period;
  return p;
}
} // namespace

TEST_CASE("qlcs: covering gives an unseen state one exact classifier per action, drawing nothing", "[core]") {
  Qlcs q("m", RuleBase(3, 1), QlcsParams{0.5, 0.9, 0.0, 0.0, true}, RngStream(3, "m"));
  const auto before = q.rng().state();
  q.value(0b110);
  CHECK(q.rng().state() == before); // cover_hash 0: no draw
  REQUIRE(q.rules().size() == 2);
  CHECK(q.rules()[0].condition.to_string() == "110");
  CHECK(q.rules()[0].action == 0);
  CHECK(q.rules()[1].condition.to_string() == "110");
  CHECK(q.rules()[1].action == 1);
  q.value(0b110); // covered: nothing more
  CHECK(q.rules().size() == 2);
}

TEST_CASE("qlcs: covering adds only the actions the matching classifiers lack, with '#' by chance cover_hash",
          "[core]") {
  // "1##" offers action 0 to state 110; action 1 is missing. With cover_hash 0.5 each bit, from
  // the left, is '#' when its draw is below 0.5; a copy of the module's stream gives the draws.
  Qlcs q("m", RuleBase::from_rules(3, 1, {rule("1##", 0, 4.0, 2)}), discovering(0, 0.5, 0), RngStream(3, "m"));
  RngStream copy = q.rng();
  std::string expected = "110";
  for (char& bit : expected)
    if (copy.uniform01() < 0.5) bit = '#';
  q.value(0b110);
  REQUIRE(q.rules().size() == 2);
  CHECK(q.rules()[1].condition.to_string() == expected);
  CHECK(q.rules()[1].action == 1);
  CHECK(q.rules()[1].q == 0.0);
  CHECK(q.rng().state() == copy.state());

  Qlcs all("m", RuleBase(3, 1), discovering(0, 1.0, 0), RngStream(3, "m"));
  all.value(0b110);
  CHECK(all.rules()[0].condition.to_string() == "###"); // every bit '#' at cover_hash 1
}

TEST_CASE("qlcs: at capacity a covering classifier replaces the fewest-visited, then the highest-Q, never a "
          "rule awaiting its update",
          "[core]") {
  // Capacity 4, full. State 11 is covered by one classifier (1 action bit: one missing besides
  // the one offered by "1#"). Candidates: "00"→0 (visits 1, Q 2), "00"→1 (visits 1, Q 7),
  // "01"→0 (visits 5, Q 9); "1#" matches and stays. The weakest: fewest visits, then highest Q:
  // "00"→1.
  const std::vector<Classifier> list{rule("00", 0, 2.0, 1), rule("00", 1, 7.0, 1), rule("01", 0, 9.0, 5),
                                     rule("1#", 0, 1.0, 0)};
  Qlcs q("m", RuleBase::from_rules(2, 1, list), discovering(4, 0.0, 0), RngStream(3, "m"));
  q.value(0b11);
  REQUIRE(q.rules().size() == 4);
  CHECK(q.rules()[1].condition.to_string() == "11");
  CHECK(q.rules()[1].action == 1);

  // A rule chosen and not yet updated is kept: select 00's lowest Q ("00"→0), then cover 11.
  Qlcs r("m", RuleBase::from_rules(2, 1, list), discovering(4, 0.0, 0), RngStream(3, "m"));
  r.rules()[0].visits = 0; // now the weakest by visits, but it will await its update
  CHECK(r.select(0b00) == 0);
  r.value(0b11);
  CHECK(r.rules()[0].condition.to_string() == "00");
  CHECK(r.rules()[1].condition.to_string() == "11"); // the next weakest went instead
  // Its update comes (covering nothing); then it may go.
  r.update(0, 1.0, std::nullopt);
  CHECK(r.rules()[0].visits == 1);
}

TEST_CASE("qlcs: the genetic step crosses and mutates two visited classifiers of the eligible set; the "
          "offspring match the state and start at the parents' mean Q",
          "[core]") {
  // State 10, two action bits. Eligible and visited: "1#"→01 (Q 1) and "10"→10 (Q 3); "#0"→00
  // is eligible but unvisited, "01"→11 does not match. Parents by the wheel on 1/(1+Q).
  const std::vector<Classifier> list{rule("1#", 0b01, 1.0, 4), rule("10", 0b10, 3.0, 2), rule("#0", 0b00, 0.0, 0),
                                     rule("01", 0b11, 5.0, 1)};
  QlcsParams p = discovering(8, 0.0, 0);
  p.discovery.crossover = 1.0;
  p.discovery.mutation = 0.3;
  Qlcs q("m", RuleBase::from_rules(2, 2, list), p, RngStream(11, "m"));
  q.value(0b10); // the eligible set of 10: 01, 10 and 00 are offered, 11 is covered by "10"→11
  const std::size_t size = q.rules().size();
  RngStream copy = q.rng();
  // The expected draws: the first parent on weights 1/2 and 1/4, the other the second; the
  // crossover's draw (always), its point 1 + floor(u·3) over the 4 symbols; 4 mutation draws each.
  const double u1 = copy.uniform01();
  const bool first_is_a = u1 * 0.75 < 0.5;
  copy.uniform01(); // the second parent: the one left
  copy.uniform01(); // crossover (chance 1)
  const std::size_t point = 1 + static_cast<std::size_t>(copy.uniform01() * 3.0);
  std::string g1 = first_is_a ? "1#01" : "1010", g2 = first_is_a ? "1010" : "1#01";
  for (std::size_t k = point; k < 4; ++k) std::swap(g1[k], g2[k]);
  for (std::string* g : {&g1, &g2})
    for (std::size_t k = 0; k < 4; ++k)
      if (copy.uniform01() < 0.3) {
        char& x = (*g)[k];
        x = k < 2 ? (x == '#' ? "10"[k] : '#') : (x == '0' ? '1' : '0');
      }
  q.genetic_step(0b10);
  CHECK(q.rng().state() == copy.state());
  // Each offspring is new unless a classifier of its condition and action is there already.
  std::vector<std::string> born;
  for (std::size_t i = size; i < q.rules().size(); ++i) {
    const Classifier& c = q.rules()[i];
    born.push_back(c.condition.to_string() + bit_string(c.action, 2));
    CHECK(c.condition.matches(0b10));
    CHECK(c.q == 2.0);
    CHECK(c.visits == 0);
  }
  std::vector<std::string> expected;
  std::set<std::string> present;
  for (std::size_t i = 0; i < size; ++i)
    present.insert(q.rules()[i].condition.to_string() + bit_string(q.rules()[i].action, 2));
  for (const std::string& g : {g1, g2})
    if (present.insert(g).second) expected.push_back(g);
  CHECK(born == expected);
}

TEST_CASE("qlcs: the genetic step follows every ga_period-th selection of a trial, and needs two visited "
          "parents",
          "[core]") {
  const std::vector<Classifier> list{rule("1#", 0, 1.0, 4), rule("1#", 1, 3.0, 2)};
  QlcsParams p = discovering(6, 0.0, 2);
  p.discovery.mutation = 0.0;
  p.discovery.crossover = 0.0; // offspring are copies of their parents: never born
  Qlcs q("m", RuleBase::from_rules(2, 1, list), p, RngStream(11, "m"));
  RngStream copy = q.rng();
  q.select(0b10); // the first selection: a Bernoulli (ε) and no genetic step
  copy.uniform01();
  CHECK(q.rng().state() == copy.state());
  q.select(0b10); // the second: ε's draw, then the step's 2 parents, crossover, 2 × 3 mutations
  for (int k = 0; k < 10; ++k) copy.uniform01();
  CHECK(q.rng().state() == copy.state());
  CHECK(q.rules().size() == 2);
  q.begin_trial(); // the count starts again
  q.select(0b10);
  copy.uniform01();
  CHECK(q.rng().state() == copy.state());

  // One visited classifier in the eligible set: no step, no draw.
  Qlcs lone("m", RuleBase::from_rules(2, 1, {rule("1#", 0, 1.0, 4), rule("1#", 1, 3.0, 0)}), p, RngStream(11, "m"));
  lone.value(0b10); // its eligible set, with nothing to cover
  RngStream c2 = lone.rng();
  lone.genetic_step(0b10);
  CHECK(lone.rng().state() == c2.state());
}
