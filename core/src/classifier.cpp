#include "dqlcs/core/classifier.hpp"

#include <cassert>

namespace dqlcs {

std::string bit_string(std::uint32_t bits, std::uint8_t length) {
  std::string s(length, '0');
  for (std::uint8_t i = 0; i < length; ++i)
    if ((bits >> (length - 1 - i)) & 1U) s[i] = '1';
  return s;
}

Condition Condition::exact(std::uint32_t state, std::uint8_t length) {
  const std::uint32_t mask = length >= 32 ? ~0U : ((1U << length) - 1U);
  return Condition{mask, state & mask, length};
}

std::optional<Condition> Condition::parse(std::string_view text) {
  if (text.size() > kMaxConditionBits) return std::nullopt;
  Condition c;
  c.length = static_cast<std::uint8_t>(text.size());
  for (const char ch : text) {
    c.care <<= 1;
    c.bits <<= 1;
    if (ch == '0') {
      c.care |= 1;
    } else if (ch == '1') {
      c.care |= 1;
      c.bits |= 1;
    } else if (ch != '#') {
      return std::nullopt;
    }
  }
  return c;
}

std::string Condition::to_string() const {
  std::string s(length, '#');
  for (std::uint8_t i = 0; i < length; ++i) {
    const std::uint32_t bit = 1U << (length - 1 - i);
    if (care & bit) s[i] = (bits & bit) ? '1' : '0';
  }
  return s;
}

int Condition::specificity() const { return __builtin_popcount(care); }

RuleBase::RuleBase(std::uint8_t condition_bits, std::uint8_t action_bits)
    : condition_bits_(condition_bits), action_bits_(action_bits) {
  assert(condition_bits <= kMaxConditionBits && action_bits <= kMaxActionBits);
}

RuleBase RuleBase::enumerate_all(std::uint8_t condition_bits, std::uint8_t action_bits, double q_init) {
  RuleBase rb(condition_bits, action_bits);
  const std::uint32_t states = 1U << condition_bits;
  const std::uint32_t actions = 1U << action_bits;
  rb.rules_.reserve(static_cast<std::size_t>(states) * actions);
  for (std::uint32_t s = 0; s < states; ++s)
    for (std::uint32_t a = 0; a < actions; ++a)
      rb.rules_.push_back(Classifier{Condition::exact(s, condition_bits), a, q_init, 0});
  rb.dense_ = true;
  return rb;
}

RuleBase RuleBase::from_rules(std::uint8_t condition_bits, std::uint8_t action_bits, std::vector<Classifier> rules) {
  RuleBase rb(condition_bits, action_bits);
  const std::size_t n = std::size_t{1} << (condition_bits + action_bits);
  bool dense = rules.size() == n;
  for (std::size_t i = 0; i < rules.size() && dense; ++i) {
    const auto state = static_cast<std::uint32_t>(i >> action_bits);
    const auto action = static_cast<std::uint32_t>(i & ((std::size_t{1} << action_bits) - 1));
    dense = rules[i].condition == Condition::exact(state, condition_bits) && rules[i].action == action;
  }
  rb.rules_ = std::move(rules);
  rb.dense_ = dense;
  return rb;
}

void RuleBase::eligible(std::uint32_t state, std::vector<std::uint32_t>& out) const {
  out.clear();
  if (dense_) {
    const std::uint32_t actions = 1U << action_bits_;
    for (std::uint32_t a = 0; a < actions; ++a) out.push_back((state << action_bits_) | a);
    return;
  }
  for (std::size_t i = 0; i < rules_.size(); ++i)
    if (rules_[i].condition.matches(state)) out.push_back(static_cast<std::uint32_t>(i));
}

void RuleBase::add(Classifier c) {
  dense_ = false;
  rules_.push_back(c);
}

void RuleBase::replace(std::size_t i, Classifier c) {
  dense_ = false;
  rules_[i] = c;
}

} // namespace dqlcs
