#include "dqlcs/core/bba.hpp"

#include <algorithm>
#include <stdexcept>

namespace dqlcs {

double specificity(const BbaClassifier& c) {
  int specified = 0;
  unsigned total = 0;
  for (const auto& cond : c.conditions) {
    specified += cond.specificity();
    total += cond.length;
  }
  return total == 0 ? 0.0 : static_cast<double>(specified) / static_cast<double>(total);
}

BucketBrigade::BucketBrigade(std::uint8_t message_bits, std::vector<BbaClassifier> classifiers, BbaParams params)
    : bits_(message_bits), mask_(message_bits >= 32 ? ~0U : (1U << message_bits) - 1U), rules_(std::move(classifiers)),
      params_(params), last_bid_(rules_.size(), 0.0) {
  if (message_bits == 0 || message_bits > kMaxConditionBits)
    throw std::invalid_argument("BucketBrigade: a message of 1 to 24 bits");
  if (params_.board_size == 0 || !(params_.bid > 0.0 && params_.bid < 1.0) || params_.head_tax < 0.0 ||
      params_.bid_tax < 0.0 || params_.producer_tax < 0.0 || params_.head_tax + params_.bid_tax > 1.0)
    throw std::invalid_argument("BucketBrigade: q >= 1, 0 < b < 1, taxes >= 0 with head + bid tax <= 1");
  for (const auto& c : rules_) {
    // §3.6.2: conditions and action are all as long as a message.
    if (c.conditions.empty() || c.action.length != bits_ ||
        std::any_of(c.conditions.begin(), c.conditions.end(), [&](const Condition& x) { return x.length != bits_; }))
      throw std::invalid_argument("BucketBrigade: every condition and action is as long as a message");
    if (!(c.strength >= 0.0)) throw std::invalid_argument("BucketBrigade: strengths are >= 0");
  }
}

BbaTick BucketBrigade::tick(std::uint32_t detected, const std::function<double()>& draw) {
  BbaTick t;
  // Step 1: the board, the detector message after the internal ones.
  std::vector<BbaMessage> board = internal_;
  board.push_back({detected & mask_, 0});
  // Step 2: who is eligible, and which message each condition matched (the first that does).
  std::vector<std::vector<std::size_t>> matched; // per eligible: a message index per condition
  for (std::uint32_t i = 0; i < rules_.size(); ++i) {
    std::vector<std::size_t> m;
    for (const auto& cond : rules_[i].conditions) {
      const auto it =
          std::find_if(board.begin(), board.end(), [&](const BbaMessage& msg) { return cond.matches(msg.bits); });
      if (it == board.end()) break;
      m.push_back(static_cast<std::size_t>(it - board.begin()));
    }
    if (m.size() != rules_[i].conditions.size()) continue;
    t.eligible.push_back(i);
    matched.push_back(std::move(m));
  }
  // The suppliers each eligible classifier would pay: those of its matched messages, each once.
  const auto suppliers_of = [&](std::size_t e) {
    std::vector<std::uint32_t> s;
    for (const std::size_t msg : matched[e])
      if (std::find(s.begin(), s.end(), board[msg].supplier) == s.end()) s.push_back(board[msg].supplier);
    return s;
  };
  // Step 3: bids, eq. 3.3, support U from the suppliers' winning bids of the last tick; a bid
  // never exceeds the bidder's strength.
  for (std::size_t e = 0; e < t.eligible.size(); ++e) {
    const BbaClassifier& c = rules_[t.eligible[e]];
    double support = 0.0;
    for (const std::uint32_t s : suppliers_of(e))
      if (s != 0) support += last_bid_[s - 1];
    t.bids.push_back(std::min(c.strength, params_.bid * specificity(c) * c.strength * (1.0 + support)));
  }
  // The roulette wheel, eq. 3.5, without replacement: one draw a winner; when every bid left is
  // 0, the first left wins.
  std::vector<std::size_t> left(t.eligible.size());
  for (std::size_t e = 0; e < left.size(); ++e) left[e] = e;
  std::vector<std::size_t> won; // indexes into eligible
  while (!left.empty() && won.size() < params_.board_size) {
    double total = 0.0;
    for (const std::size_t e : left) total += t.bids[e];
    const double r = draw() * total;
    std::size_t pick = 0;
    double acc = 0.0;
    for (std::size_t k = 0; k < left.size(); ++k) {
      if (t.bids[left[k]] <= 0.0) continue;
      pick = k; // the last with a bid, should rounding carry r to the total
      acc += t.bids[left[k]];
      if (r < acc) break;
    }
    won.push_back(left[pick]);
    left.erase(left.begin() + static_cast<std::ptrdiff_t>(pick));
  }
  // Steps 4–5: the winners post, '#' in the action passing the first condition's message through.
  std::vector<BbaMessage> next_internal;
  std::vector<std::uint32_t> external;
  for (const std::size_t e : won) {
    const std::uint32_t i = t.eligible[e];
    const BbaClassifier& c = rules_[i];
    const std::uint32_t through = board[matched[e].front()].bits & ~c.action.care & mask_;
    const BbaMessage msg{(c.action.bits & c.action.care) | through, i + 1};
    t.winners.push_back(i);
    t.posted.push_back(msg);
    if (c.external) {
      t.effector.push_back(msg.bits);
      external.push_back(i);
    } else {
      next_internal.push_back(msg);
    }
  }
  // Step 6: credit, every amount from the strengths at the tick's start.
  std::vector<BbaEntry> acct(rules_.size());
  for (std::uint32_t i = 0; i < rules_.size(); ++i) {
    acct[i].classifier = i;
    acct[i].before = rules_[i].strength;
    acct[i].taxes = params_.head_tax * rules_[i].strength;
  }
  for (std::size_t e = 0; e < t.eligible.size(); ++e)
    acct[t.eligible[e]].taxes += params_.bid_tax * rules_[t.eligible[e]].strength;
  for (const std::size_t e : won) {
    const std::uint32_t i = t.eligible[e];
    BbaClassifier& c = rules_[i];
    ++c.wins;
    acct[i].bid_paid = t.bids[e];
    acct[i].taxes += std::min(1.0, params_.producer_tax * static_cast<double>(c.wins)) * c.strength;
    const auto suppliers = suppliers_of(e);
    const double share = t.bids[e] / static_cast<double>(suppliers.size());
    for (const std::uint32_t s : suppliers) {
      if (s == 0)
        to_detectors_total_ += share;
      else
        acct[s - 1].received += share;
    }
  }
  for (std::uint32_t i = 0; i < rules_.size(); ++i) {
    BbaEntry& a = acct[i];
    a.taxes = std::min(a.taxes, a.before - a.bid_paid); // taxes never take a strength below 0
    a.after = a.before - a.bid_paid - a.taxes + a.received;
    rules_[i].strength = a.after;
    taxes_total_ += a.taxes;
    if (a.after != a.before || a.bid_paid != 0.0 || a.received != 0.0) t.accounts.push_back(a);
  }
  std::fill(last_bid_.begin(), last_bid_.end(), 0.0);
  for (const std::size_t e : won) last_bid_[t.eligible[e]] = t.bids[e];
  internal_ = std::move(next_internal);
  last_external_ = std::move(external);
  return t;
}

std::vector<BbaEntry> BucketBrigade::payoff(double amount) {
  std::vector<BbaEntry> accounts;
  if (last_external_.empty()) return accounts;
  const double share = amount / static_cast<double>(last_external_.size());
  for (const std::uint32_t i : last_external_) {
    BbaEntry a;
    a.classifier = i;
    a.before = rules_[i].strength;
    a.after = std::max(0.0, a.before + share); // a penalty takes a strength to 0, not below
    a.payoff = a.after - a.before;
    rules_[i].strength = a.after;
    payoff_total_ += a.payoff;
    accounts.push_back(a);
  }
  return accounts;
}

void BucketBrigade::end_trial() {
  internal_.clear();
  last_external_.clear();
  std::fill(last_bid_.begin(), last_bid_.end(), 0.0);
}

} // namespace dqlcs
