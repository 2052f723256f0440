#pragma once
// Simulation time: an integer count of nanoseconds in a strong type (DESIGN §2).
// The same type serves as an instant (since the start of a trial) and as a duration.
#include <cmath>
#include <compare>
#include <cstdint>
#include <limits>
#include <stdexcept>

namespace dqlcs {

class SimTime {
public:
  constexpr SimTime() = default;

  static constexpr SimTime from_ns(std::int64_t ns) { return SimTime{ns}; }
  static constexpr SimTime from_us(std::int64_t us) { return SimTime{us * 1'000}; }
  static constexpr SimTime from_ms(std::int64_t ms) { return SimTime{ms * 1'000'000}; }
  static constexpr SimTime from_s(std::int64_t s) { return SimTime{s * 1'000'000'000}; }
  /// The longest span a real number converts to: about 292 years of nanoseconds, halved so that
  /// a sum of two such spans still fits.
  static constexpr double kMaxSeconds = 4.6e9;
  /// Seconds given as a real number, rounded to the nearest nanosecond (ties away from zero).
  /// A non-finite or out-of-range value is a bug upstream (the DSL bounds every time-valued
  /// key): it throws rather than wrap into garbage.
  static SimTime from_seconds(double s) { return SimTime{to_ns(s * 1e9)}; }
  static constexpr SimTime zero() { return SimTime{0}; }
  static constexpr SimTime max() { return SimTime{std::numeric_limits<std::int64_t>::max()}; }

  [[nodiscard]] constexpr std::int64_t ns() const { return ns_; }
  [[nodiscard]] constexpr double seconds() const { return static_cast<double>(ns_) * 1e-9; }
  [[nodiscard]] constexpr double milliseconds() const { return static_cast<double>(ns_) * 1e-6; }

  constexpr auto operator<=>(const SimTime&) const = default;
  constexpr SimTime& operator+=(SimTime o) {
    ns_ += o.ns_;
    return *this;
  }
  constexpr SimTime& operator-=(SimTime o) {
    ns_ -= o.ns_;
    return *this;
  }
  friend constexpr SimTime operator+(SimTime a, SimTime b) { return SimTime{a.ns_ + b.ns_}; }
  friend constexpr SimTime operator-(SimTime a, SimTime b) { return SimTime{a.ns_ - b.ns_}; }
  friend constexpr SimTime operator*(SimTime a, std::int64_t k) { return SimTime{a.ns_ * k}; }
  friend constexpr SimTime operator*(std::int64_t k, SimTime a) { return SimTime{a.ns_ * k}; }
  /// Scales a duration by a real factor, rounded to the nearest nanosecond.
  [[nodiscard]] SimTime scaled(double factor) const { return SimTime{to_ns(static_cast<double>(ns_) * factor)}; }

private:
  static std::int64_t to_ns(double ns) {
    if (!(std::abs(ns) <= kMaxSeconds * 1e9))
      throw std::range_error("simulated time out of range (not finite, or over 4.6e9 s)");
    return static_cast<std::int64_t>(std::llround(ns));
  }
  constexpr explicit SimTime(std::int64_t ns) : ns_(ns) {}
  std::int64_t ns_ = 0;
};

} // namespace dqlcs
