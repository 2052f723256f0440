#include "dqlcs/core/rng.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>

namespace dqlcs {

RngStream::RngStream(std::uint64_t seed) {
  SplitMix64 mix(seed);
  for (auto& w : s_) w = mix.next();
}

namespace {

/// A polynomial over GF(2) of degree < 256, reduced modulo the engine's characteristic polynomial
/// P(x): bit i of word w is the coefficient of x^(64w + i).
using Residue = std::array<std::uint64_t, 4>;
/// P(x) − x^256. P was found by Berlekamp–Massey on 1024 bits of the engine's output; x^(2^128)
/// mod P is the published jump polynomial of xoshiro256 (Blackman, Vigna 2018).
constexpr Residue kCharacteristicLow{0x9d116f2bb0f0f001ULL, 0x0280002bcefd1a5eULL, 0x04b4edcf26259f85ULL,
                                     0x0003c03c3f3ecb19ULL};

/// a·b mod P, by Horner's rule from b's highest coefficient: r ← r·x mod P, plus a where b has
/// the coefficient. In plain words, not array elements, so that a compiler's constant evaluation
/// of the table below stays within its step limit (clang's is about a million).
constexpr Residue product(const Residue& a, const Residue& b) {
  const std::uint64_t a0 = a[0], a1 = a[1], a2 = a[2], a3 = a[3];
  const std::uint64_t p0 = kCharacteristicLow[0], p1 = kCharacteristicLow[1], p2 = kCharacteristicLow[2],
                      p3 = kCharacteristicLow[3];
  std::uint64_t r0 = 0, r1 = 0, r2 = 0, r3 = 0;
  for (int w = 3; w >= 0; --w) {
    const std::uint64_t bw = b[static_cast<std::size_t>(w)];
    for (int i = 63; i >= 0; --i) {
      const std::uint64_t carry = 0 - (r3 >> 63); // all ones when r·x reaches x^256
      r3 = ((r3 << 1) | (r2 >> 63)) ^ (carry & p3);
      r2 = ((r2 << 1) | (r1 >> 63)) ^ (carry & p2);
      r1 = ((r1 << 1) | (r0 >> 63)) ^ (carry & p1);
      r0 = (r0 << 1) ^ (carry & p0);
      const std::uint64_t take = 0 - ((bw >> i) & 1U);
      r0 ^= take & a0;
      r1 ^= take & a1;
      r2 ^= take & a2;
      r3 ^= take & a3;
    }
  }
  return Residue{r0, r1, r2, r3};
}

/// x^(2^k) mod P for k = 0..63.
constexpr std::array<Residue, 64> x_to_powers_of_two() {
  std::array<Residue, 64> t{};
  t[0] = Residue{2, 0, 0, 0};
  for (std::size_t k = 1; k < t.size(); ++k) t[k] = product(t[k - 1], t[k - 1]);
  return t;
}

} // namespace

RngStream::Discard::Discard(std::uint64_t steps) {
  static constexpr std::array<Residue, 64> kSquares = x_to_powers_of_two();
  Residue j{1, 0, 0, 0}; // x^steps = Π x^(2^k) over steps' bits k
  for (std::size_t k = 0; k < 64; ++k)
    if ((steps >> k) & 1U) j = product(j, kSquares[k]);
  polynomial_ = j;
}

void RngStream::Discard::operator()(RngStream& stream) const {
  // x^steps = J(x) mod P, and P(M) = 0 for the transition M, so M^steps s = J(M) s = Σ J_i M^i s.
  std::array<std::uint64_t, 4> sum{};
  for (int i = 0; i < 256; ++i) {
    if ((polynomial_[i / 64] >> (i % 64)) & 1U)
      for (int w = 0; w < 4; ++w) sum[w] ^= stream.s_[w];
    advance(stream.s_);
  }
  stream.s_ = sum;
}

void RngStream::discard(std::uint64_t steps) { Discard{steps}(*this); }

std::int64_t RngStream::uniform_int(std::int64_t lo, std::int64_t hi) {
  assert(lo <= hi);
  const auto span = static_cast<std::uint64_t>(hi) - static_cast<std::uint64_t>(lo);
  if (span == ~std::uint64_t{0}) return static_cast<std::int64_t>(next_u64());
  return static_cast<std::int64_t>(static_cast<std::uint64_t>(lo) + below(span + 1));
}

double RngStream::uniform01() { return static_cast<double>(next_u64() >> 11) * 0x1.0p-53; }

bool RngStream::bernoulli(double p) { return uniform01() < p; }

double RngStream::normal(double mean, double sd) {
  if (has_spare_) {
    has_spare_ = false;
    return mean + sd * spare_;
  }
  double u = 0.0;
  double v = 0.0;
  double s = 0.0;
  do {
    u = 2.0 * uniform01() - 1.0;
    v = 2.0 * uniform01() - 1.0;
    s = u * u + v * v;
  } while (s >= 1.0 || s == 0.0);
  const double f = std::sqrt(-2.0 * std::log(s) / s);
  spare_ = v * f;
  has_spare_ = true;
  return mean + sd * u * f;
}

std::size_t roulette_wheel(const std::vector<double>& weight, double u) {
  double total = 0.0;
  for (const double w : weight) total += w;
  if (!(total > 0.0))
    return std::min(weight.size() - 1, static_cast<std::size_t>(u * static_cast<double>(weight.size())));
  const double r = u * total;
  std::size_t pick = 0;
  double acc = 0.0;
  for (std::size_t k = 0; k < weight.size(); ++k) {
    if (weight[k] <= 0.0) continue;
    pick = k; // the last with a weight, should rounding carry r to the total
    acc += weight[k];
    if (r < acc) break;
  }
  return pick;
}

} // namespace dqlcs
