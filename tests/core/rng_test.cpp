#include "dqlcs/core/rng.hpp"

#include <catch2/catch.hpp>

#include <array>
#include <cmath>

using namespace dqlcs;

TEST_CASE("rng: xoshiro256** matches the reference outputs for state 1 2 3 4", "[core]") {
  auto r = RngStream::from_state({1, 2, 3, 4});
  CHECK(r.next_u64() == 11520ULL);
  CHECK(r.next_u64() == 0ULL);
  CHECK(r.next_u64() == 1509978240ULL);
  CHECK(r.next_u64() == 1215971899390074240ULL);
}

TEST_CASE("rng: a named stream's first values are pinned", "[core]") {
  // A change here changes every scenario's output: regenerate the golden files on purpose only.
  RngStream r(42, "learner.approach");
  CHECK(r.next_u64() == 0x71b95585e8470a2aULL);
  CHECK(r.next_u64() == 0x1f4bad18a0023d2eULL);
  CHECK(r.next_u64() == 0x09929f1105e3de34ULL);
  CHECK(r.next_u64() == 0xa38a104e6854a339ULL);
  CHECK(stream_seed(42, "learner.approach") == 2783268929343137063ULL);
}

TEST_CASE("rng: streams of different names or seeds differ", "[core]") {
  RngStream a(1, "sonar.left");
  RngStream b(1, "sonar.right");
  RngStream c(2, "sonar.left");
  const auto x = a.next_u64();
  CHECK(x != b.next_u64());
  CHECK(x != c.next_u64());
}

TEST_CASE("rng: below(n) stays in range and is close to uniform", "[core]") {
  RngStream r(7, "test");
  std::array<int, 6> counts{};
  for (int i = 0; i < 60000; ++i) ++counts[r.below(6)];
  for (const int c : counts) CHECK(std::abs(c - 10000) < 400);
  for (int i = 0; i < 1000; ++i) {
    const auto v = r.uniform_int(-3, 3);
    CHECK((v >= -3 && v <= 3));
  }
  CHECK(r.below(1) == 0);
}

TEST_CASE("rng: uniform01 lies in 0 to 1 with mean 1/2 - bernoulli honours its bounds", "[core]") {
  RngStream r(9, "test");
  double sum = 0.0;
  for (int i = 0; i < 100000; ++i) {
    const double u = r.uniform01();
    REQUIRE(u >= 0.0);
    REQUIRE(u < 1.0);
    sum += u;
  }
  CHECK(std::abs(sum / 100000 - 0.5) < 0.01);
  int hits = 0;
  for (int i = 0; i < 10000; ++i) hits += r.bernoulli(0.1);
  CHECK(std::abs(hits - 1000) < 120);
  for (int i = 0; i < 100; ++i) {
    CHECK_FALSE(r.bernoulli(0.0));
    CHECK(r.bernoulli(1.0));
  }
}

TEST_CASE("rng: normal draws have the asked mean and deviation", "[core]") {
  RngStream r(11, "test");
  double sum = 0.0;
  double sq = 0.0;
  const int n = 100000;
  for (int i = 0; i < n; ++i) {
    const double x = r.normal(2.0, 3.0);
    sum += x;
    sq += x * x;
  }
  const double mean = sum / n;
  CHECK(std::abs(mean - 2.0) < 0.05);
  CHECK(std::abs(std::sqrt(sq / n - mean * mean) - 3.0) < 0.05);
}

TEST_CASE("rng: discard(k) leaves a stream where k draws would", "[core]") {
  // Below 256 steps the jump polynomial is x^k itself; from 256 on it is reduced modulo the
  // engine's characteristic polynomial, which a wrong coefficient would betray.
  for (const std::uint64_t k : {0ULL, 1ULL, 2ULL, 63ULL, 64ULL, 255ULL, 256ULL, 257ULL, 1000ULL, 65537ULL, 250000ULL}) {
    RngStream drawn(3, "discard"), skipped(3, "discard");
    for (std::uint64_t i = 0; i < k; ++i) drawn.next_u64();
    skipped.discard(k);
    CHECK(skipped.state() == drawn.state());
    CHECK(skipped.next_u64() == drawn.next_u64());
  }
  // Jumps compose, far beyond what a test could draw.
  RngStream once(4, "discard"), twice(4, "discard");
  once.discard((1ULL << 62) + 12345);
  twice.discard(1ULL << 62);
  twice.discard(12345);
  CHECK(once.state() == twice.state());
}
