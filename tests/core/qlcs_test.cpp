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
