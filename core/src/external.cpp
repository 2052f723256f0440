#include "dqlcs/core/external.hpp"

#include <algorithm>
#include <cassert>
#include <stdexcept>

namespace dqlcs {

ExternalLearner::ExternalLearner(Architecture arch, std::uint32_t module, std::vector<SessionLearning> sessions)
    : arch_(std::move(arch)), module_(module), sessions_(std::move(sessions)) {
  assert(module_ < arch_.modules.size() && arch_.modules[module_].actions && !sessions_.empty());
  assert(std::none_of(arch_.modules[module_].inputs.begin(), arch_.modules[module_].inputs.end(),
                      [](const ModuleInput& in) { return in.from_module; }));
}

void ExternalLearner::begin_session(std::uint32_t index, const Session& /*session*/) {
  assert(index < sessions_.size());
  session_ = index;
}

void ExternalLearner::begin_trial([[maybe_unused]] const TrialContext& ctx) {
  assert(ctx.session == session_);
  cycles_ = 0;
  trial_cost_ = 0.0;
  last_cost_ = 0.0;
  at_goal_ = false;
  stall_.reset();
  stall_counter_ = 0;
}

Decision ExternalLearner::on_percept(const Percept& p) {
  const SessionLearning& s = sessions_[session_];
  percept_ = p;
  state_ = arch_.encode(module_, p, {});
  at_goal_ = s.goal.reached(p);
  last_cost_ = cycles_ > 0 ? s.costs.cost(p) : 0.0;
  trial_cost_ += last_cost_;
  Decision d;
  d.module = module_;
  d.state = state_;
  if (at_goal_) {
    d.kind = Decision::Kind::goal;
  } else if (cycles_ >= s.max_cycles) {
    d.kind = Decision::Kind::timeout;
  } else {
    stall_counter_ = stall_.next(arch_, std::span(&module_, 1), p);
    d.kind = Decision::Kind::await;
  }
  return d;
}

void ExternalLearner::on_estop() {
  last_cost_ = sessions_[session_].costs.estop_cost;
  if (cycles_ > 0) trial_cost_ += last_cost_;
}

Decision ExternalLearner::choose(std::uint32_t action_bits) {
  const ModuleDef& m = arch_.modules[module_];
  if (action_bits >= (1U << m.output_bits)) throw std::out_of_range("external learner: no such action");
  ++cycles_;
  Decision d;
  d.kind = Decision::Kind::act;
  d.module = module_;
  d.state = state_;
  d.action_bits = action_bits;
  d.action = m.actions->decode(action_bits);
  d.stall_counter = stall_counter_;
  return d;
}

} // namespace dqlcs
