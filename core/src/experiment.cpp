#include "dqlcs/core/experiment.hpp"

namespace dqlcs {

std::string_view to_string(Outcome o) {
  switch (o) {
  case Outcome::goal: return "goal";
  case Outcome::timeout: return "timeout";
  case Outcome::estop: return "estop";
  case Outcome::link_failure: return "link_failure";
  }
  return "?";
}

std::uint32_t ExperimentPlan::start_for(std::uint32_t trial) const {
  std::uint32_t idx = 0;
  for (const auto& b : starts)
    if (trial >= b.first && trial <= b.last) idx = b.start_index;
  return idx;
}

std::vector<TrialRecord> run_experiment(World& world, Agent& agent, const ExperimentPlan& plan,
                                        const std::function<void(const TrialRecord&)>& on_trial) {
  std::vector<TrialRecord> out;
  out.reserve(plan.trials);
  for (std::uint32_t t = 1; t <= plan.trials; ++t) {
    const TrialContext ctx{t, plan.start_for(t)};
    TrialRecord rec{t, ctx.start_index, world.run_trial(ctx, agent)};
    if (on_trial) on_trial(rec);
    out.push_back(rec);
  }
  return out;
}

double mean_cycles(const std::vector<TrialRecord>& records, std::uint32_t first, std::uint32_t last) {
  double sum = 0.0;
  std::uint32_t n = 0;
  for (const auto& r : records)
    if (r.trial >= first && r.trial <= last) {
      sum += r.result.cycles;
      ++n;
    }
  return n == 0 ? 0.0 : sum / n;
}

} // namespace dqlcs
