#include "dqlcs/core/rng.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>

namespace dqlcs {

RngStream::RngStream(std::uint64_t seed) {
  SplitMix64 mix(seed);
  for (auto& w : s_) w = mix.next();
}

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
