#include "dqlcs/core/dqlcs.hpp"

#include <algorithm>
#include <cassert>

namespace dqlcs {

std::uint8_t Architecture::condition_bits(std::uint32_t module) const {
  unsigned n = 0;
  for (const auto& in : modules[module].inputs) n += width(modules[module], in);
  return static_cast<std::uint8_t>(n);
}

std::uint8_t Architecture::message_bits(std::uint32_t module) const {
  const ModuleDef& m = modules[module];
  return static_cast<std::uint8_t>(m.output_bits + (m.message == Message::action ? 0 : condition_bits(module)));
}

std::uint32_t Architecture::message(std::uint32_t module, std::uint32_t state, std::uint32_t action) const {
  if (modules[module].message == Message::action) return action;
  return (action << condition_bits(module)) | state;
}

std::uint32_t Architecture::encode(std::uint32_t module, const Percept& p,
                                   const std::vector<std::uint32_t>& outputs) const {
  const ModuleDef& m = modules[module];
  std::uint32_t state = 0;
  for (const auto& in : m.inputs) {
    const std::uint8_t w = width(m, in);
    const std::uint32_t v = in.from_module ? outputs[in.module] : sensor_value(p, in.sensor);
    state = (state << w) | (v & ((1U << w) - 1U));
  }
  return state;
}

std::uint32_t Architecture::field(std::uint32_t module, std::uint32_t state, std::size_t i) const {
  const ModuleDef& m = modules[module];
  assert(i < m.inputs.size());
  unsigned shift = 0;
  for (std::size_t j = m.inputs.size(); j-- > i + 1;) shift += width(m, m.inputs[j]);
  return (state >> shift) & ((1U << width(m, m.inputs[i])) - 1U);
}

std::vector<std::uint32_t> Architecture::closure(std::uint32_t root) const {
  // Depth-first post-order: every module after the modules it reads. The graph is acyclic (the
  // DSL checks), so the recursion ends.
  std::vector<std::uint32_t> order;
  std::vector<bool> seen(modules.size(), false);
  auto visit = [&](auto&& self, std::uint32_t m) -> void {
    if (seen[m]) return;
    seen[m] = true;
    for (const auto& in : modules[m].inputs)
      if (in.from_module) self(self, in.module);
    order.push_back(m);
  };
  visit(visit, root);
  return order;
}

std::uint32_t StallCounter::next(const Architecture& a, std::span<const std::uint32_t> modules, const Percept& p) {
  current_.clear();
  for (const auto m : modules)
    for (const auto& in : a.modules[m].inputs)
      if (!in.from_module) current_.push_back(sensor_value(p, in.sensor));
  count_ = (has_previous_ && previous_ == current_) ? count_ + 1 : 0;
  std::swap(previous_, current_);
  has_previous_ = true;
  return count_;
}

DqlcsAgent::DqlcsAgent(Architecture arch, std::vector<SessionLearning> sessions, std::vector<ModuleLearner> learners,
                       RngStream mediator, UpdateObserver* observer)
    : arch_(std::move(arch)), sessions_(std::move(sessions)), learners_(std::move(learners)), mediator_(mediator),
      observer_(observer), pending_(arch_.modules.size()), xcs_books_(arch_.modules.size()),
      output_(arch_.modules.size(), 0), message_(arch_.modules.size(), 0), state_(arch_.modules.size(), 0) {
  assert(learners_.size() == arch_.modules.size() && !sessions_.empty());
}

bool DqlcsAgent::drives(std::uint32_t module) const {
  if (driver_) return *driver_ == module;
  return std::find(arch_.peer->members.begin(), arch_.peer->members.end(), module) != arch_.peer->members.end();
}

NamedStreams DqlcsAgent::random_streams() {
  NamedStreams out;
  for (auto& l : learners_) out.push_back({learner_stream_name(l.name()), &l.rng()});
  out.push_back({"mediator", &mediator_});
  return out;
}

void DqlcsAgent::begin_session(std::uint32_t index, const Session& session) {
  assert(index < sessions_.size() && (session.driver || arch_.peer));
  session_ = index;
  driver_ = session.driver;
  in_session_ = true;
  const SessionLearning& s = sessions_[index];
  order_.clear();
  if (driver_) {
    order_ = arch_.closure(*driver_);
  } else {
    for (const auto m : arch_.peer->members)
      for (const auto x : arch_.closure(m))
        if (std::find(order_.begin(), order_.end(), x) == order_.end()) order_.push_back(x);
  }
  for (std::size_t m = 0; m < learners_.size(); ++m) {
    const bool learns = s.learns[m];
    learners_[m].set_learning(learns && arch_.modules[m].learns());
    // A frozen module is a fixed reactive map (§6.2.2.3): its lowest-Q rule (ε = 0 when greedy),
    // ties broken as the session says; a learning module keeps its own ε and tie-breaking.
    learners_[m].set_epsilon(!learns && s.frozen_greedy ? 0.0 : arch_.modules[m].params.epsilon);
    if (learns)
      learners_[m].set_ties(arch_.modules[m].params.ties);
    else
      learners_[m].set_ties(s.frozen_ties, stream_seed(s.freeze_seed, arch_.modules[m].name));
  }
}

void DqlcsAgent::begin_trial(const TrialContext& ctx) {
  assert(in_session_ && ctx.session == session_);
  ctx_ = ctx;
  cycles_ = 0;
  trial_cost_ = 0.0;
  for (auto& p : pending_) p.reset();
  for (auto& b : xcs_books_) b.reset();
  for (auto& l : learners_)
    if (l.kind() == LearnerKind::bba)
      l.bba().end_trial(); // the board is wiped between trials
    else if (l.kind() == LearnerKind::xcs)
      l.xcs().end_trial(); // a problem cut short leaves its last action set unrewarded
    else
      l.qlcs().begin_trial();
  stall_.reset();
}

std::uint32_t DqlcsAgent::encode(std::uint32_t module, const Percept& p) const {
  return arch_.encode(module, p, message_);
}

std::string DqlcsAgent::raw_sensors(std::uint32_t module, const Percept& p) const {
  std::string bits;
  for (const auto& in : arch_.modules[module].inputs)
    bits += in.from_module ? raw_sensors(in.module, p)
                           : bit_string(sensor_value(p, in.sensor), arch_.width(arch_.modules[module], in));
  return bits;
}

DqlcsAgent::Pending DqlcsAgent::pending_for(std::uint32_t module, std::uint32_t rule, std::uint32_t state,
                                            const Percept& p) const {
  Pending out{rule, state};
  if (observer_ == nullptr) return out;
  out.sensors = raw_sensors(module, p);
  const ModuleDef& m = arch_.modules[module];
  for (const auto& in : m.inputs)
    if (in.from_module)
      out.inputs += (out.inputs.empty() ? "" : " ") + arch_.modules[in.module].name + "=" +
          bit_string(message_[in.module], arch_.width(m, in));
  return out;
}

double DqlcsAgent::cost_for(std::uint32_t module, const Percept& p, double total) const {
  const SessionLearning& s = sessions_[session_];
  if (s.credit == Credit::holistic || drives(module)) return total;
  return s.costs.cost_for(p, module);
}

void DqlcsAgent::drop(std::uint32_t module) {
  if (pending_[module] && learners_[module].kind() == LearnerKind::bba) learners_[module].bba().withdraw();
  if (pending_[module] && learners_[module].kind() == LearnerKind::xcs) learners_[module].xcs().withdraw();
  if (pending_[module] && learners_[module].kind() == LearnerKind::qlcs)
    learners_[module].qlcs().withdraw(pending_[module]->rule);
  pending_[module].reset();
}

void DqlcsAgent::observe(std::uint32_t module, std::uint32_t cycle, EconomyRecord::Event e, const BbaEntry& a,
                         bool won) {
  EconomyRecord r;
  r.trial = ctx_.trial;
  r.cycle = cycle;
  r.module = &learners_[module].name();
  r.event = e;
  r.classifier = a.classifier + 1;
  r.won = won;
  r.before = a.before;
  r.after = a.after;
  r.bid_paid = a.bid_paid;
  r.taxes = a.taxes;
  r.received = a.received;
  r.payoff = a.payoff;
  observer_->on_economy(r);
}

void DqlcsAgent::observe(std::uint32_t module, const XcsUpdate& u) {
  auto& books = xcs_books_[module];
  if (observer_ == nullptr || !books) return;
  books->q_before = u.prediction_before; // the action set's fitness-weighted prediction (a reward)
  books->q_after = u.prediction_after;
  observer_->on_update(*books);
  books.reset();
}

void DqlcsAgent::observe(std::uint32_t module, std::uint32_t cycle, const BbaTick& t) {
  if (observer_ == nullptr) return;
  // Births and deaths as rows of their own, so that a classifier's rows chain (each one's
  // `before` the last one's `after`): covering's before the tick's accounts, the chaining
  // operator's and the GA's after.
  const auto births = [&](bool after) {
    for (const auto& b : t.births) {
      const bool covering = b.by == BbaBirth::By::cover_detector || b.by == BbaBirth::By::cover_effector;
      if (covering == after) continue;
      if (b.died) observe(module, cycle, EconomyRecord::Event::died, {b.classifier, b.died->strength, 0.0}, false);
      observe(module, cycle, EconomyRecord::Event::born, {b.classifier, 0.0, b.strength}, false);
    }
  };
  births(false);
  for (const auto& a : t.accounts)
    observe(module, cycle, EconomyRecord::Event::tick, a,
            std::find(t.winners.begin(), t.winners.end(), a.classifier) != t.winners.end());
  births(true);
}

UpdateRecord DqlcsAgent::update_record(std::uint32_t module, const Pending& pending, std::string action, double cost,
                                       std::optional<std::uint32_t> next_state, bool terminal) const {
  const std::uint8_t cbits = arch_.condition_bits(module);
  UpdateRecord r;
  r.trial = ctx_.trial;
  r.cycle = cycles_;
  r.module = &learners_[module].name();
  r.condition = bit_string(pending.state, cbits);
  r.action = std::move(action);
  r.cost = cost;
  r.next_condition = next_state ? bit_string(*next_state, cbits) : std::string{};
  r.terminal = terminal;
  r.sensors = pending.sensors;
  r.inputs = pending.inputs;
  return r;
}

void DqlcsAgent::credit(std::uint32_t module, double cost, std::optional<std::uint32_t> next_state, bool terminal) {
  auto& pending = pending_[module];
  if (!pending) return;
  if (learners_[module].kind() == LearnerKind::bba) {
    // The goal is sensed in a state (next_state is set); an E-stop has none.
    BbaLearner& b = learners_[module].bba();
    for (const auto& a : b.reinforce(cost, terminal && next_state.has_value()))
      if (observer_ != nullptr) observe(module, cycles_, EconomyRecord::Event::payoff, a, false);
    pending.reset();
    return;
  }
  if (learners_[module].kind() == LearnerKind::xcs) {
    XcsLearner& x = learners_[module].xcs();
    const bool at_goal = terminal && next_state.has_value();
    x.reinforce(cost, at_goal, terminal);
    if (observer_ != nullptr && x.params().learning) {
      xcs_books_[module] =
          update_record(module, *pending, bit_string(output_[module], x.action_bits()), cost, next_state, terminal);
      if (terminal)
        if (auto u = x.xcs().take_update()) observe(module, *u);
    }
    pending.reset();
    return;
  }
  Qlcs& q = learners_[module].qlcs();
  const QUpdate u = q.update(pending->rule, cost, terminal ? std::nullopt : next_state);
  if (observer_ != nullptr && q.params().learning) { // a frozen module's non-updates are not written
    UpdateRecord r =
        update_record(module, *pending, bit_string(q.rules()[pending->rule].action, q.rules().action_bits()), cost,
                      next_state, terminal);
    r.q_before = u.q_before;
    r.q_after = u.q_after;
    observer_->on_update(r);
  }
  pending.reset();
}

Decision DqlcsAgent::on_percept(const Percept& p) {
  const SessionLearning& s = sessions_[session_];
  const bool at_goal = s.goal.reached(p);
  const bool acted = cycles_ > 0;
  const double total = s.costs.cost(p);
  if (acted) trial_cost_ += total;
  const bool timeout = !at_goal && cycles_ >= s.max_cycles;

  // Inputs first: credit each module's last choice with V(its condition now), then choose anew.
  std::vector<ModuleChoice> nominations; // Peer: the members' choices, in member order
  std::uint32_t driver_state = 0;
  for (const auto m : order_) {
    const std::uint32_t state = encode(m, p);
    state_[m] = state;
    credit(m, cost_for(m, p, total), state, at_goal);
    if (drives(m)) driver_state = state;
    if (at_goal || (timeout && drives(m))) continue;
    ModuleChoice c = learners_[m].select(state);
    if (c.tick) observe(m, cycles_ + 1, *c.tick);
    if (learners_[m].kind() == LearnerKind::xcs)
      if (auto u = learners_[m].xcs().xcs().take_update()) observe(m, *u);
    output_[m] = c.action;
    message_[m] = arch_.message(m, state, output_[m]);
    pending_[m] = pending_for(m, c.rule, state, p);
    if (arch_.peer && !driver_ && drives(m)) nominations.push_back(std::move(c));
  }

  Decision d;
  d.state = driver_state;
  d.module = driver_.value_or(0);
  if (at_goal) {
    d.kind = Decision::Kind::goal;
    return d;
  }
  if (timeout) {
    for (std::uint32_t m = 0; m < pending_.size(); ++m) drop(m); // choices made for a cycle that will not run
    d.kind = Decision::Kind::timeout;
    return d;
  }

  const std::uint32_t stall_counter = stall_.next(arch_, order_, p); // §5.3.5

  std::uint32_t driver = driver_.value_or(0);
  if (driver_ && s.delegate > 0.0 && !s.delegates.empty()) {
    // Delegation: at most one mover this cycle; only a mover's choice is credited next cycle.
    std::optional<std::uint32_t> delegated;
    if (mediator_.bernoulli(s.delegate)) delegated = s.delegates[mediator_.below(s.delegates.size())];
    for (const auto m : s.delegates)
      if (m != delegated) drop(m);
    if (delegated) {
      drop(driver);
      driver = *delegated;
    }
  }
  if (!driver_) {
    // The Peer mediator: the lowest-Q nomination with probability 1-ε (ties at random), else any.
    const auto& members = arch_.peer->members;
    std::size_t pick = 0;
    if (mediator_.bernoulli(arch_.peer->epsilon)) {
      pick = mediator_.below(members.size());
    } else {
      double lowest = nominations[0].rank;
      for (std::size_t i = 1; i < members.size(); ++i) lowest = std::min(lowest, nominations[i].rank);
      std::vector<std::size_t> best;
      for (std::size_t i = 0; i < members.size(); ++i)
        if (nominations[i].rank == lowest) best.push_back(i);
      pick = best.size() == 1 ? best[0] : best[mediator_.below(best.size())];
    }
    driver = members[pick];
    for (std::size_t i = 0; i < members.size(); ++i) // only the nominator is reinforced
      if (i != pick) drop(members[i]);
  }
  ++cycles_;
  d.kind = Decision::Kind::act;
  d.module = driver;
  d.state = state_[driver];
  d.action_bits = output_[driver];
  d.action = arch_.modules[driver].actions->decode(d.action_bits);
  d.stall_counter = stall_counter;
  return d;
}

void DqlcsAgent::on_estop() {
  // The E-stop's cost reaches every module with a choice to answer for, as a terminal outcome.
  const double cost = sessions_[session_].costs.estop_cost;
  if (cycles_ > 0) trial_cost_ += cost;
  for (const auto m : order_) credit(m, cost, std::nullopt, true);
}

std::vector<SharedClassifier> DqlcsAgent::offer(std::uint32_t m) const {
  std::vector<SharedClassifier> out;
  for (std::uint32_t u = 0; u < learners_.size(); ++u) {
    if (learners_[u].kind() == LearnerKind::xcs) continue; // the DSL refuses sharing with XCS modules
    for (auto& c : learners_[u].kind() == LearnerKind::qlcs ? best_classifiers(learners_[u].rules(), u, m)
                                                            : best_classifiers(learners_[u].bba().economy(), u, m))
      out.push_back(std::move(c));
  }
  return out;
}

MergeOutcome DqlcsAgent::take(const SharedClassifier& c, MergeRule rule) {
  if (c.module >= learners_.size()) return MergeOutcome::unmatched;
  ModuleLearner& l = learners_[c.module];
  if (l.kind() == LearnerKind::xcs) return MergeOutcome::unmatched;
  const bool bba = l.kind() == LearnerKind::bba;
  if (bba != c.bba.has_value() || (!bba && l.rules().action_bits() != c.action_bits)) return MergeOutcome::unmatched;
  const auto& learns = sessions_[session_].learns;
  if (c.module < learns.size() && !learns[c.module]) return MergeOutcome::kept;
  return bba ? merge_classifier(l.bba().economy(), c, rule) : merge_classifier(l.rules(), c, rule);
}

} // namespace dqlcs
