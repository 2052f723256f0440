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
