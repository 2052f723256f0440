#pragma once
// Portable random numbers (DESIGN §2): our own engine (xoshiro256**, seeded through SplitMix64)
// and our own distributions, so a seed gives the same draws with any compiler and standard library.
// Every device and learner draws from its own stream, derived from (scenario seed, stream name).
#include <array>
#include <cassert>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace dqlcs {

/// SplitMix64 (Steele, Lea, Flood 2014): seeds the main engine and mixes stream names.
class SplitMix64 {
public:
  explicit constexpr SplitMix64(std::uint64_t seed) : state_(seed) {}
  constexpr std::uint64_t next() {
    std::uint64_t z = (state_ += 0x9E3779B97F4A7C15ULL);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31);
  }

private:
  std::uint64_t state_;
};

/// 64-bit FNV-1a of a stream name.
constexpr std::uint64_t fnv1a64(std::string_view s) {
  std::uint64_t h = 0xCBF29CE484222325ULL;
  for (const char c : s) {
    h ^= static_cast<std::uint8_t>(c);
    h *= 0x100000001B3ULL;
  }
  return h;
}

/// The seed of the stream `name` under scenario seed `seed`.
constexpr std::uint64_t stream_seed(std::uint64_t seed, std::string_view name) {
  SplitMix64 mix(seed ^ fnv1a64(name));
  mix.next();
  return mix.next();
}

/// A named random stream: xoshiro256** (Blackman, Vigna 2018) plus our own distributions.
class RngStream {
public:
  explicit RngStream(std::uint64_t seed);
  RngStream(std::uint64_t scenario_seed, std::string_view name) : RngStream(stream_seed(scenario_seed, name)) {}
  /// An engine with the given raw state (not all zero), e.g. to check against reference outputs.
  static RngStream from_state(const std::array<std::uint64_t, 4>& state) {
    RngStream r(0);
    r.s_ = state;
    return r;
  }

  /// Everything that decides the stream's future draws: the engine's words and the polar
  /// method's spare normal value (a checkpoint saves this and resumes the stream exactly).
  struct State {
    std::array<std::uint64_t, 4> words{};
    double spare = 0.0;
    bool has_spare = false;
    bool operator==(const State&) const = default;
  };
  [[nodiscard]] State state() const { return {s_, spare_, has_spare_}; }
  void restore(const State& st) {
    s_ = st.words;
    spare_ = st.spare;
    has_spare_ = st.has_spare;
  }

  std::uint64_t next_u64() {
    const std::uint64_t result = scramble(s_[1]);
    advance(s_);
    return result;
  }
  /// The stream as `steps` calls of next_u64() would leave it, without making them: the state
  /// times x^steps modulo the engine's characteristic polynomial (#32).
  void discard(std::uint64_t steps);
  /// discard(steps) with its polynomial computed once, for many streams or many times.
  class Discard {
  public:
    explicit Discard(std::uint64_t steps);    ///< at most 64 products of polynomials
    void operator()(RngStream& stream) const; ///< 256 steps of the engine

  private:
    std::array<std::uint64_t, 4> polynomial_{}; ///< x^steps mod the characteristic polynomial
  };
  /// Uniform integer in [0, n), n >= 1, without modulo bias (Lemire's method with rejection).
  std::uint64_t below(std::uint64_t n) {
    assert(n >= 1);
    // Lemire (2019): multiply-shift with a rejection threshold; exact uniformity.
    std::uint64_t high = 0;
    std::uint64_t low = 0;
    mul128(next_u64(), n, high, low);
    if (low < n) {
      const std::uint64_t threshold = (0 - n) % n;
      while (low < threshold) mul128(next_u64(), n, high, low);
    }
    return high;
  }
  /// Uniform integer in [lo, hi] (inclusive), lo <= hi.
  std::int64_t uniform_int(std::int64_t lo, std::int64_t hi);
  /// Uniform real in [0, 1) with 53 random bits.
  double uniform01();
  /// Uniform real in [lo, hi).
  double uniform_real(double lo, double hi) { return lo + (hi - lo) * uniform01(); }
  /// true with probability p (p <= 0: never draws true; p >= 1: always true). Always consumes one draw.
  bool bernoulli(double p);
  /// Normal(mean, sd) by the Marsaglia polar method; the spare value is kept for the next call.
  double normal(double mean, double sd);

private:
  static constexpr std::uint64_t rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
  /// The ** scrambler: the output a state gives, from its second word.
  static constexpr std::uint64_t scramble(std::uint64_t s1) { return rotl(s1 * 5, 7) * 9; }
  /// One step of the engine's linear state transition (over GF(2)).
  static constexpr void advance(std::array<std::uint64_t, 4>& s) {
    const std::uint64_t t = s[1] << 17;
    s[2] ^= s[0];
    s[3] ^= s[1];
    s[1] ^= s[2];
    s[0] ^= s[3];
    s[2] ^= t;
    s[3] = rotl(s[3], 45);
  }
  /// The full 128-bit product a·b as (high, low) 64-bit halves; the same bits either way.
  static constexpr void mul128(std::uint64_t a, std::uint64_t b, std::uint64_t& hi, std::uint64_t& lo) {
#ifdef __SIZEOF_INT128__
    __extension__ typedef unsigned __int128 u128;
    const u128 p = static_cast<u128>(a) * b;
    hi = static_cast<std::uint64_t>(p >> 64);
    lo = static_cast<std::uint64_t>(p);
#else
    const std::uint64_t a_lo = a & 0xFFFFFFFFULL, a_hi = a >> 32;
    const std::uint64_t b_lo = b & 0xFFFFFFFFULL, b_hi = b >> 32;
    const std::uint64_t p0 = a_lo * b_lo, p1 = a_lo * b_hi, p2 = a_hi * b_lo, p3 = a_hi * b_hi;
    const std::uint64_t mid = (p0 >> 32) + (p1 & 0xFFFFFFFFULL) + (p2 & 0xFFFFFFFFULL);
    lo = (mid << 32) | (p0 & 0xFFFFFFFFULL);
    hi = p3 + (p1 >> 32) + (p2 >> 32) + (mid >> 32);
#endif
  }

  std::array<std::uint64_t, 4> s_{};
  double spare_ = 0.0;
  bool has_spare_ = false;
};

/// The roulette wheel of eq. 3.5 on one uniform draw u in [0,1): index k with probability
/// weight[k] / Σ weight (weights >= 0, at least one). When every weight is 0 the same draw picks
/// one uniformly, so that no order of the candidates decides.
std::size_t roulette_wheel(const std::vector<double>& weight, double u);

/// A stream by the name it was seeded from (stream_seed), as a device or learner lists its own
/// for a checkpoint.
struct NamedStream {
  std::string name;
  RngStream* stream = nullptr;
};
using NamedStreams = std::vector<NamedStream>;

} // namespace dqlcs
