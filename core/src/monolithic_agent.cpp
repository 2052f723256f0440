#include "dqlcs/core/monolithic_agent.hpp"

namespace dqlcs {

MonolithicAgent::MonolithicAgent(TaskSpec task, Qlcs learner, UpdateObserver* observer)
    : task_(std::move(task)), learner_(std::move(learner)), observer_(observer) {}

void MonolithicAgent::begin_trial(const TrialContext& ctx) {
  ctx_ = ctx;
  cycles_ = 0;
  trial_cost_ = 0.0;
  last_rule_.reset();
  previous_state_.reset();
  stall_counter_ = 0;
}

void MonolithicAgent::credit(double cost, std::optional<std::uint32_t> next_state, bool terminal,
                             const std::string& next_text) {
  if (!last_rule_) return;
  trial_cost_ += cost;
  const QUpdate u = learner_.update(*last_rule_, cost, terminal ? std::nullopt : next_state);
  if (observer_ != nullptr) {
    const Classifier& c = learner_.rules()[*last_rule_];
    UpdateRecord r;
    r.trial = ctx_.trial;
    r.cycle = cycles_;
    r.module = &learner_.name();
    r.condition = bit_string(last_state_, task_.inputs.bits());
    r.action = bit_string(c.action, learner_.rules().action_bits());
    r.cost = cost;
    r.next_condition = next_text;
    r.terminal = terminal;
    r.q_before = u.q_before;
    r.q_after = u.q_after;
    observer_->on_update(r);
  }
  last_rule_.reset();
}

Decision MonolithicAgent::on_percept(const Percept& p) {
  const std::uint32_t state = task_.inputs.encode(p);
  const bool at_goal = task_.goal.reached(p);
  credit(task_.costs.cost(p), state, at_goal, bit_string(state, task_.inputs.bits()));

  Decision d;
  d.state = state;
  if (at_goal) {
    d.kind = Decision::Kind::goal;
    return d;
  }
  if (cycles_ >= task_.max_cycles) {
    d.kind = Decision::Kind::timeout;
    return d;
  }
  // §5.3.5: a repeated decoded state increments the stall counter; a change resets it.
  stall_counter_ = (previous_state_ && *previous_state_ == state) ? stall_counter_ + 1 : 0;
  previous_state_ = state;

  const std::uint32_t rule = learner_.select(state);
  last_rule_ = rule;
  last_state_ = state;
  ++cycles_;
  d.kind = Decision::Kind::act;
  d.action_bits = learner_.rules()[rule].action;
  d.action = task_.actions.decode(d.action_bits);
  d.stall_counter = stall_counter_;
  return d;
}

void MonolithicAgent::on_estop() { credit(task_.costs.estop_cost, std::nullopt, true, std::string{}); }

} // namespace dqlcs
