#pragma once
// Records text, the format of checkpoints and of a sweep shard's run files: one record a line,
// each a keyword and its fields separated by single spaces. A string is written as its length,
// a colon and its bytes ("5:hello"), so it may hold spaces and newlines; a double as the 16 hex
// digits of its bits, so it comes back exact. The last line, "end <sha256>", hashes everything
// before it: a truncated or edited file is refused, not half-read.
#include "dqlcs/app/output/sha256.hpp"

#include <fmt/format.h>

#include <bit>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>

namespace dqlcs::app::records {

/// Appends records: a keyword, then fields, each after one space.
class Writer {
public:
  Writer& key(std::string_view k) {
    if (!text_.empty()) text_ += '\n';
    text_ += k;
    return *this;
  }
  Writer& u64(std::uint64_t v) {
    text_ += fmt::format(" {}", v);
    return *this;
  }
  Writer& i64(std::int64_t v) {
    text_ += fmt::format(" {}", v);
    return *this;
  }
  Writer& f64(double v) {
    text_ += fmt::format(" {:016x}", std::bit_cast<std::uint64_t>(v));
    return *this;
  }
  Writer& str(std::string_view s) {
    text_ += fmt::format(" {}:", s.size());
    text_ += s;
    return *this;
  }
  [[nodiscard]] std::string finish() const {
    const std::string body = text_ + '\n';
    return body + "end " + sha256_hex(body) + '\n';
  }

private:
  std::string text_;
};

struct Damaged : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// Reads what Writer wrote, failing with the line it stopped at.
/// The largest magnitude of a learner's number read back from a file dqlcs wrote (a rule base's
/// Q, strength, prediction, error or fitness; a checkpoint's; a shard run's). A run from any
/// scenario `check` accepts stays far below it (costs and payoffs of at most 1e12 a cycle, over at
/// most a few million cycles), and it is far from overflow: sums and products of such numbers over
/// any run stay finite, so an edited file cannot turn a run into inf and nan.
inline constexpr double kMaxSavedValue = 1e30;

class Reader {
public:
  explicit Reader(std::string_view text) : t_(text) {}
  void key(std::string_view k) {
    if (pos_ > 0) expect('\n');
    const std::string_view got = word();
    if (got != k) fail(fmt::format("expected a '{}' record, found '{}'", k, got));
  }
  std::uint64_t u64() { return number<std::uint64_t>(); }
  std::int64_t i64() { return number<std::int64_t>(); }
  std::uint32_t u32() {
    const std::uint64_t v = u64();
    if (v > UINT32_MAX) fail("a count out of range");
    return static_cast<std::uint32_t>(v);
  }
  bool flag() {
    const std::uint64_t v = u64();
    if (v > 1) fail("a flag that is neither 0 nor 1");
    return v == 1;
  }
  /// A number of a saved learner (a Q, a strength): finite and within ±kMaxSavedValue.
  double saved_value() {
    const double v = f64();
    if (!std::isfinite(v) || std::fabs(v) > kMaxSavedValue) fail("a saved value that is not finite or past +-1e30");
    return v;
  }
  double f64() {
    expect(' ');
    const std::string_view w = word();
    std::uint64_t bits = 0;
    const auto [end, ec] = std::from_chars(w.data(), w.data() + w.size(), bits, 16);
    if (w.size() != 16 || ec != std::errc{} || end != w.data() + w.size()) fail("a malformed number");
    return std::bit_cast<double>(bits);
  }
  std::string str() {
    expect(' ');
    const std::size_t colon = t_.find(':', pos_);
    if (colon == std::string_view::npos) fail("a malformed string");
    std::size_t n = 0;
    const auto [end, ec] = std::from_chars(t_.data() + pos_, t_.data() + colon, n);
    if (ec != std::errc{} || end != t_.data() + colon || n > t_.size() - colon - 1) fail("a malformed string");
    std::string s(t_.substr(colon + 1, n));
    for (const char c : s) line_ += c == '\n';
    pos_ = colon + 1 + n;
    return s;
  }
  /// Nothing may follow the last record but its newline.
  void finish() {
    expect('\n');
    if (pos_ != t_.size()) fail("records after the last one");
  }
  [[noreturn]] void fail(const std::string& what) const { throw Damaged(fmt::format("line {}: {}", line_, what)); }

private:
  void expect(char c) {
    if (pos_ >= t_.size() || t_[pos_] != c) fail(c == '\n' ? "a record runs on past its fields" : "a missing field");
    line_ += c == '\n';
    ++pos_;
  }
  std::string_view word() {
    const std::size_t end = t_.find_first_of(" \n", pos_);
    const std::string_view w = t_.substr(pos_, end == std::string_view::npos ? std::string_view::npos : end - pos_);
    pos_ += w.size();
    return w;
  }
  template <class T>
  T number() {
    expect(' ');
    const std::string_view w = word();
    T v{};
    const auto [end, ec] = std::from_chars(w.data(), w.data() + w.size(), v);
    if (w.empty() || ec != std::errc{} || end != w.data() + w.size()) fail("a malformed number");
    return v;
  }
  std::string_view t_;
  std::size_t pos_ = 0;
  std::size_t line_ = 1;
};

/// The records of `text` before its "end <sha256>" line, when that line hashes them and the
/// text starts with `magic`; nullopt with `error` saying which is not so.
inline std::optional<std::string_view> verified_body(std::string_view text, std::string_view magic,
                                                     std::string_view what, std::string& error) {
  const std::size_t tail = text.size() >= 2 ? text.rfind('\n', text.size() - 2) : std::string_view::npos;
  if (!text.starts_with(magic) || tail == std::string_view::npos) {
    error = fmt::format("not a {} of this version (its first line is not '{}')", what, magic);
    return std::nullopt;
  }
  const std::string_view body = text.substr(0, tail + 1);
  if (text.substr(tail + 1) != "end " + sha256_hex(body) + '\n') {
    error =
        fmt::format("the {} is damaged: it is truncated, or its bytes do not match the hash on its last line", what);
    return std::nullopt;
  }
  return body;
}

} // namespace dqlcs::app::records
