#include "dqlcs/core/bba.hpp"
#include "dqlcs/core/rng.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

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

std::optional<BbaCondition> BbaCondition::parse(std::string_view text) {
  MessageTag tag = MessageTag::any;
  if (text.size() >= 2 && text[1] == ':') {
    if (text[0] != 'd' && text[0] != 'i') return std::nullopt;
    tag = text[0] == 'd' ? MessageTag::detector : MessageTag::internal;
    text.remove_prefix(2);
  }
  const auto c = Condition::parse(text);
  if (!c || c->length == 0) return std::nullopt;
  return BbaCondition(*c, tag);
}

std::string BbaCondition::tagged() const {
  const char* prefix = reads == MessageTag::detector ? "d:" : reads == MessageTag::internal ? "i:" : "";
  return prefix + to_string();
}

BucketBrigade::BucketBrigade(std::uint8_t message_bits, std::vector<BbaClassifier> classifiers, BbaParams params)
    : bits_(message_bits), mask_(message_bits >= 32 ? ~0U : (1U << message_bits) - 1U), rules_(std::move(classifiers)),
      params_(params), last_bid_(rules_.size(), 0.0) {
  if (message_bits == 0 || message_bits > kMaxConditionBits)
    throw std::invalid_argument("BucketBrigade: a message of 1 to 24 bits");
  if (params_.board_size == 0 || !(params_.bid > 0.0 && params_.bid < 1.0) || params_.head_tax < 0.0 ||
      params_.bid_tax < 0.0 || params_.producer_tax < 0.0 || params_.head_tax + params_.bid_tax > 1.0 ||
      !(params_.chaining >= 0.0 && params_.chaining <= 1.0))
    throw std::invalid_argument(
        "BucketBrigade: q >= 1, 0 < b < 1, taxes >= 0 with head + bid tax <= 1, 0 <= chaining <= 1");
  for (const auto& c : rules_) {
    // §3.6.2: conditions and action are all as long as a message.
    if (c.conditions.empty() || c.action.length != bits_ ||
        std::any_of(c.conditions.begin(), c.conditions.end(), [&](const Condition& x) { return x.length != bits_; }))
      throw std::invalid_argument("BucketBrigade: every condition and action is as long as a message");
    if (!(c.strength >= 0.0)) throw std::invalid_argument("BucketBrigade: strengths are >= 0");
  }
  start_total_ = total_strength();
}

double BucketBrigade::total_strength() const {
  double s = 0.0;
  for (const auto& c : rules_) s += c.strength;
  return s;
}

BbaTick BucketBrigade::tick(std::uint32_t detected, const std::function<double()>& draw) {
  BbaTick t;
  ++ticks_;
  // Step 1: the board, the detector message after the internal ones.
  Board b{internal_, {}};
  b.messages.push_back({detected & mask_, 0});
  match(b, t);
  // Covering (§3.7.1): a message no classifier matches gets one that does (cover detector); a
  // board that only internal actions would answer gets one with an external action for the
  // detectors' message (cover effector).
  if (params_.cover && (t.eligible.empty() || std::none_of(t.eligible.begin(), t.eligible.end(), [&](std::uint32_t i) {
                          return rules_[i].external;
                        })))
    cover(b, t, draw);
  bid(b, t);
  const std::vector<std::size_t> won = auction(t, draw);
  std::vector<BbaMessage> next_internal;
  std::vector<std::uint32_t> external;
  post(b, won, t, next_internal, external);
  std::fill(last_bid_.begin(), last_bid_.end(), 0.0);
  if (!params_.learning) {
    for (const std::size_t e : won) last_bid_[t.eligible[e]] = t.bids[e];
    internal_ = std::move(next_internal);
    last_external_ = std::move(external);
    active_.clear();
    before_.clear();
    return t;
  }
  const std::vector<BbaEntry> acct = credit(b, won, t);
  for (const std::size_t e : won) last_bid_[t.eligible[e]] = t.bids[e];
  internal_ = std::move(next_internal);
  last_external_ = std::move(external);
  // The chaining operator looks at the last tick's winners, then this tick's become the last.
  if (params_.chaining > 0.0) {
    for (auto& birth : chain(acct, t.winners, draw)) t.births.push_back(std::move(birth));
    remember_winners(b, won, t);
  }
  // Step 7: the genetic algorithm, on its schedule.
  if (params_.discovery.ga_period > 0 && ticks_ % params_.discovery.ga_period == 0)
    for (auto& birth : genetic_step(draw)) t.births.push_back(std::move(birth));
  return t;
}

void BucketBrigade::match(Board& b, BbaTick& t) const {
  for (std::uint32_t i = 0; i < rules_.size(); ++i) {
    std::vector<std::size_t> m;
    for (const auto& cond : rules_[i].conditions) {
      std::size_t k = 0;
      while (k < b.messages.size() && !cond.reads_message(b.messages[k].bits, b.is_detectors(k))) ++k;
      if (k == b.messages.size()) break;
      m.push_back(k);
    }
    if (m.size() != rules_[i].conditions.size()) continue;
    t.eligible.push_back(i);
    b.matched.push_back(std::move(m));
  }
}

void BucketBrigade::cover(Board& b, BbaTick& t, const std::function<double()>& draw) {
  const bool detector = t.eligible.empty();
  const std::uint32_t message = b.messages.back().bits;
  std::string condition;
  for (int bit = bits_ - 1; bit >= 0; --bit) {
    const char c = (message >> bit) & 1U ? '1' : '0';
    condition += detector && params_.discovery.cover_hash > 0.0 && draw() < params_.discovery.cover_hash ? '#' : c;
  }
  std::string action;
  for (int bit = bits_ - 1; bit >= 0; --bit) action += draw() < 0.5 ? '0' : '1';
  BbaClassifier c;
  c.conditions.emplace_back(*Condition::parse(condition), params_.list_reads());
  c.action = *Condition::parse(action);
  c.external = true;
  c.strength = params_.initial_strength;
  const BbaBirth birth =
      place(std::move(c), detector ? BbaBirth::By::cover_detector : BbaBirth::By::cover_effector, t.eligible);
  const auto gone = std::find(t.eligible.begin(), t.eligible.end(), birth.classifier);
  if (gone != t.eligible.end()) { // every classifier was eligible: the weakest of them made room
    b.matched.erase(b.matched.begin() + (gone - t.eligible.begin()));
    t.eligible.erase(gone);
  }
  for (auto& msg : b.messages)
    if (birth.died && msg.supplier == birth.classifier + 1) msg.supplier = 0; // its supplier is gone
  const auto at = std::lower_bound(t.eligible.begin(), t.eligible.end(), birth.classifier);
  b.matched.insert(b.matched.begin() + (at - t.eligible.begin()), std::vector<std::size_t>{b.messages.size() - 1});
  t.eligible.insert(at, birth.classifier);
  t.births.push_back(birth);
}

std::vector<std::uint32_t> BucketBrigade::suppliers_of(const Board& b, std::size_t e) const {
  std::vector<std::uint32_t> s;
  const auto add = [&](std::uint32_t supplier) {
    if (std::find(s.begin(), s.end(), supplier) == s.end()) s.push_back(supplier);
  };
  for (const std::size_t msg : b.matched[e]) {
    if (b.is_detectors(msg) && params_.environment_suppliers && !last_external_.empty())
      for (const std::uint32_t i : last_external_) add(i + 1); // the detectors' message: who changed the world
    else
      add(b.messages[msg].supplier);
  }
  return s;
}

// Bids, eq. 3.3, support U from the winning bids of the last tick that posted the internal
// messages matched (the detectors' message brings none, even from the environment's suppliers:
// a chain through the world would otherwise raise every bid by the last one); a bid never
// exceeds the bidder's strength.
void BucketBrigade::bid(const Board& b, BbaTick& t) const {
  for (std::size_t e = 0; e < t.eligible.size(); ++e) {
    const BbaClassifier& c = rules_[t.eligible[e]];
    double support = 0.0;
    std::vector<std::uint32_t> counted;
    for (const std::size_t msg : b.matched[e]) {
      const std::uint32_t s = b.messages[msg].supplier;
      if (s == 0 || std::find(counted.begin(), counted.end(), s) != counted.end()) continue;
      counted.push_back(s);
      support += last_bid_[s - 1];
    }
    t.bids.push_back(std::min(c.strength, params_.bid * specificity(c) * c.strength * (1.0 + support)));
  }
}

// The roulette wheel, eq. 3.5, without replacement: one draw a winner (uniform among those left
// when every bid left is 0). The output interface effects one external message a tick (§3.3),
// and the robot acts every tick: the first slot goes to an external classifier when any is
// eligible, drawn among those alone, and the q − 1 others to internal messages.
std::vector<std::size_t> BucketBrigade::auction(const BbaTick& t, const std::function<double()>& draw) const {
  std::vector<std::size_t> won; // indexes into eligible
  std::vector<double> bids_left;
  for (const bool external : {true, false}) {
    std::vector<std::size_t> left;
    for (std::size_t e = 0; e < t.eligible.size(); ++e)
      if (rules_[t.eligible[e]].external == external) left.push_back(e);
    const std::size_t slots = external ? 1 : params_.board_size - won.size(); // q >= 1
    if (!params_.learning) {                                                  // frozen: the highest bids, first on ties
      std::stable_sort(left.begin(), left.end(), [&](std::size_t a, std::size_t b) { return t.bids[a] > t.bids[b]; });
      left.resize(std::min(left.size(), slots));
      won.insert(won.end(), left.begin(), left.end());
      continue;
    }
    for (std::size_t k = 0; k < slots && !left.empty(); ++k) {
      bids_left.clear();
      for (const std::size_t e : left) bids_left.push_back(t.bids[e]);
      const std::size_t pick = roulette_wheel(bids_left, draw());
      won.push_back(left[pick]);
      left.erase(left.begin() + static_cast<std::ptrdiff_t>(pick));
    }
  }
  return won;
}

// The winners post, '#' in the action passing the first condition's message through.
void BucketBrigade::post(const Board& b, const std::vector<std::size_t>& won, BbaTick& t,
                         std::vector<BbaMessage>& internal, std::vector<std::uint32_t>& external) const {
  for (const std::size_t e : won) {
    const std::uint32_t i = t.eligible[e];
    const BbaClassifier& c = rules_[i];
    const std::uint32_t through = b.messages[b.matched[e].front()].bits & ~c.action.care & mask_;
    const BbaMessage msg{(c.action.bits & c.action.care) | through, i + 1};
    t.winners.push_back(i);
    t.posted.push_back(msg);
    if (c.external) {
      t.effector.push_back(msg.bits);
      external.push_back(i);
    } else {
      internal.push_back(msg);
    }
  }
}

// Credit, every amount from the strengths at the tick's start.
std::vector<BbaEntry> BucketBrigade::credit(const Board& b, const std::vector<std::size_t>& won, BbaTick& t) {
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
    const auto suppliers = suppliers_of(b, e);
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
  return acct;
}

void BucketBrigade::remember_winners(const Board& b, const std::vector<std::size_t>& won, const BbaTick& t) {
  before_.clear();
  for (const Activation& a : active_) before_.push_back(a.classifier);
  active_.clear();
  for (const std::size_t e : won) {
    Activation a{t.eligible[e], t.bids[e], 0.0, {}};
    for (const std::size_t msg : b.matched[e]) {
      const std::uint32_t s = b.messages[msg].supplier;
      if (!b.is_detectors(msg) && s != 0) a.suppliers.push_back(s - 1);
    }
    active_.push_back(std::move(a));
  }
}

BbaBirth BucketBrigade::place(BbaClassifier c, BbaBirth::By by, const std::vector<std::uint32_t>& keep) {
  BbaBirth birth;
  birth.by = by;
  born_total_ += c.strength;
  birth.strength = c.strength;
  ++births_[static_cast<std::size_t>(by)];
  c.born = ticks_;
  if (params_.discovery.capacity == 0 || rules_.size() < params_.discovery.capacity) {
    birth.classifier = static_cast<std::uint32_t>(rules_.size());
    rules_.push_back(std::move(c));
    last_bid_.push_back(0.0);
    return birth;
  }
  // The weakest not kept (first on ties); the weakest of all when every one is kept.
  std::optional<std::uint32_t> weakest;
  for (int pass = 0; pass < 2 && !weakest; ++pass)
    for (std::uint32_t i = 0; i < rules_.size(); ++i) {
      if (pass == 0 && std::find(keep.begin(), keep.end(), i) != keep.end()) continue;
      if (!weakest || rules_[i].strength < rules_[*weakest].strength) weakest = i;
    }
  const std::uint32_t i = *weakest;
  birth.classifier = i;
  died_total_ += rules_[i].strength;
  ++deaths_;
  birth.died = std::move(rules_[i]);
  rules_[i] = std::move(c);
  last_bid_[i] = 0.0;
  // What the dead classifier posted is paid for to no one, and earns it no payoff.
  for (auto& msg : internal_)
    if (msg.supplier == i + 1) msg.supplier = 0;
  last_external_.erase(std::remove(last_external_.begin(), last_external_.end(), i), last_external_.end());
  // Nor does the chaining operator see it as having been active.
  std::erase_if(active_, [&](const Activation& a) { return a.classifier == i; });
  for (Activation& a : active_) std::erase(a.suppliers, i);
  std::erase(before_, i);
  return birth;
}

std::vector<BbaCondition> BucketBrigade::pair_conditions(const BbaClassifier& c2, std::uint32_t message) const {
  std::vector<BbaCondition> out;
  for (const auto& k : c2.conditions)
    if (k.reads != MessageTag::internal) out.push_back(k);
  if (params_.chaining_couples) out.emplace_back(Condition::exact(message, bits_), MessageTag::internal);
  return out;
}

bool BucketBrigade::chained(std::uint32_t c1, std::uint32_t c2) const {
  for (const BbaClassifier& a : rules_) {
    if (a.external || a.conditions != rules_[c1].conditions || a.action.specificity() != bits_) continue;
    // A second half for a's message: C2 itself, when it is one (a coupled pair); another
    // classifier, for the uncoupled control.
    const auto want = pair_conditions(rules_[c2], a.action.bits);
    for (std::uint32_t b = 0; b < rules_.size(); ++b)
      if ((params_.chaining_couples || b != c2) && rules_[b].external == rules_[c2].external &&
          rules_[b].action == rules_[c2].action && rules_[b].conditions == want)
        return true;
  }
  return false;
}

std::vector<BbaBirth> BucketBrigade::chain(const std::vector<BbaEntry>& accounts,
                                           const std::vector<std::uint32_t>& winners,
                                           const std::function<double()>& draw) {
  // Payoff from the environment and from this tick's consumers: did C2's post make a profit?
  std::optional<std::pair<std::uint32_t, std::uint32_t>> pair; // C1, C2
  for (const Activation& a : active_) {
    if (!(a.payoff + accounts[a.classifier].received > a.bid)) continue;
    for (const std::uint32_t c1 : before_) {
      if (c1 == a.classifier || std::find(a.suppliers.begin(), a.suppliers.end(), c1) != a.suppliers.end() ||
          chained(c1, a.classifier))
        continue;
      if (params_.chaining < 1.0 && !(draw() < params_.chaining)) continue;
      pair = {c1, a.classifier};
      break;
    }
    if (pair) break;
  }
  if (!pair) return {};
  // M: the lowest message no internal classifier posts, so that each pair's coupling is its own.
  std::vector<std::uint32_t> used;
  for (const BbaClassifier& c : rules_)
    if (!c.external && c.action.specificity() == bits_) used.push_back(c.action.bits);
  std::sort(used.begin(), used.end());
  std::uint32_t message = 0;
  for (const std::uint32_t u : used) {
    if (u > message) break;
    if (u == message) ++message;
  }
  if (message > mask_) return {}; // every message is some pair's already
  const auto [c1, c2] = *pair;
  BbaClassifier first;
  first.conditions = rules_[c1].conditions;
  first.action = Condition::exact(message, bits_);
  first.external = false;
  first.strength = rules_[c1].strength;
  BbaClassifier second;
  second.conditions = pair_conditions(rules_[c2], message);
  second.action = rules_[c2].action;
  second.external = rules_[c2].external;
  second.strength = rules_[c2].strength;
  std::vector<std::uint32_t> keep = winners;
  keep.push_back(c1);
  keep.push_back(c2);
  std::vector<BbaBirth> births;
  births.push_back(place(std::move(first), BbaBirth::By::chaining, keep));
  keep.push_back(births.front().classifier);
  births.push_back(place(std::move(second), BbaBirth::By::chaining, keep));
  return births;
}

namespace {

/// A classifier's genome: its conditions, then its action, as symbols.
std::string genome(const BbaClassifier& c) {
  std::string g;
  for (const auto& cond : c.conditions) g += cond.to_string();
  return g + c.action.to_string();
}

BbaClassifier from_genome(const std::string& g, const BbaClassifier& shape) {
  BbaClassifier c;
  std::size_t at = 0;
  for (const auto& cond : shape.conditions) {
    c.conditions.emplace_back(*Condition::parse(g.substr(at, cond.length)), cond.reads);
    at += cond.length;
  }
  c.action = *Condition::parse(g.substr(at));
  c.external = shape.external;
  return c;
}

} // namespace

std::vector<BbaBirth> BucketBrigade::genetic_step(const std::function<double()>& draw) {
  if (rules_.size() < 2) return {};
  // Parents by strength (eq. 3.5's wheel over the list, the first parent left out for the second).
  const auto roulette = [&](std::optional<std::uint32_t> except) {
    std::vector<double> strength;
    std::vector<std::uint32_t> who;
    for (std::uint32_t i = 0; i < rules_.size(); ++i)
      if (i != except) {
        strength.push_back(rules_[i].strength);
        who.push_back(i);
      }
    return who[roulette_wheel(strength, draw())];
  };
  const std::uint32_t p1 = roulette(std::nullopt);
  const std::uint32_t p2 = roulette(p1);
  // Offspring of the same shape as their parents (the genomes are as long when the conditions
  // are as many; otherwise each child keeps its own parent's shape and no crossing is done).
  std::string g1 = genome(rules_[p1]), g2 = genome(rules_[p2]);
  if (draw() < params_.discovery.crossover && g1.size() == g2.size() && g1.size() >= 2) {
    const auto point =
        std::min(g1.size() - 1, 1 + static_cast<std::size_t>(draw() * static_cast<double>(g1.size() - 1)));
    for (std::size_t k = point; k < g1.size(); ++k) std::swap(g1[k], g2[k]);
  }
  for (std::string* g : {&g1, &g2})
    for (char& ch : *g)
      if (draw() < params_.discovery.mutation) {
        const char* others = ch == '0' ? "1#" : ch == '1' ? "0#" : "01";
        ch = others[draw() < 0.5 ? 0 : 1];
      }
  const double strength = (rules_[p1].strength + rules_[p2].strength) / 2.0;
  BbaClassifier c1 = from_genome(g1, rules_[p1]), c2 = from_genome(g2, rules_[p2]);
  c1.strength = c2.strength = strength;
  std::vector<BbaBirth> births;
  births.push_back(place(std::move(c1), BbaBirth::By::genetic, {p1, p2}));
  births.push_back(place(std::move(c2), BbaBirth::By::genetic, {p1, p2, births.front().classifier}));
  return births;
}

std::vector<BbaEntry> BucketBrigade::payoff(double amount) {
  std::vector<BbaEntry> accounts;
  if (last_external_.empty() || !params_.learning) return accounts;
  const double share = amount / static_cast<double>(last_external_.size());
  for (const std::uint32_t i : last_external_) {
    BbaEntry a;
    a.classifier = i;
    a.before = rules_[i].strength;
    a.after = std::max(0.0, a.before + share); // a penalty takes a strength to 0, not below
    a.payoff = a.after - a.before;
    rules_[i].strength = a.after;
    payoff_total_ += a.payoff;
    for (Activation& act : active_)
      if (act.classifier == i) act.payoff += a.payoff;
    accounts.push_back(a);
  }
  return accounts;
}

void BucketBrigade::end_trial() {
  internal_.clear();
  last_external_.clear();
  active_.clear();
  before_.clear();
  std::fill(last_bid_.begin(), last_bid_.end(), 0.0);
}

void BucketBrigade::receive_strength(std::uint32_t i, double s) {
  shared_total_ += s - rules_.at(i).strength;
  rules_[i].strength = s;
}

BucketBrigade::Ledger BucketBrigade::ledger() const {
  Ledger l;
  l.ticks = ticks_;
  l.start = start_total_;
  l.payoff = payoff_total_;
  l.taxes = taxes_total_;
  l.to_detectors = to_detectors_total_;
  l.born = born_total_;
  l.died = died_total_;
  l.shared = shared_total_;
  std::copy(std::begin(births_), std::end(births_), std::begin(l.births));
  l.deaths = deaths_;
  return l;
}

void BucketBrigade::restore(std::vector<BbaClassifier> classifiers, const std::optional<Ledger>& saved) {
  rules_ = std::move(classifiers);
  last_bid_.assign(rules_.size(), 0.0);
  internal_.clear();
  last_external_.clear();
  active_.clear();
  before_.clear();
  Ledger l;
  if (saved)
    l = *saved;
  else
    l.start = total_strength();
  start_total_ = l.start;
  ticks_ = l.ticks;
  payoff_total_ = l.payoff;
  taxes_total_ = l.taxes;
  to_detectors_total_ = l.to_detectors;
  born_total_ = l.born;
  died_total_ = l.died;
  shared_total_ = l.shared;
  std::copy(std::begin(l.births), std::end(l.births), std::begin(births_));
  deaths_ = l.deaths;
}

} // namespace dqlcs
