#pragma once
// The monolithic QLCS of §6.1 / §6.2.2.1-2: one module whose condition is the chosen sensor bits
// and whose action indexes the robot-action tables.
#include "dqlcs/core/agent.hpp"
#include "dqlcs/core/qlcs.hpp"
#include "dqlcs/core/task.hpp"

#include <optional>

namespace dqlcs {

struct TaskSpec {
  InputMap inputs;
  ActionCodec actions;
  CostModel costs;
  GoalTest goal;
  std::uint32_t max_cycles = 50; ///< at most this many actions a trial (§6.1)
};

class MonolithicAgent final : public Agent {
public:
  MonolithicAgent(TaskSpec task, Qlcs learner, UpdateObserver* observer = nullptr);

  void begin_trial(const TrialContext& ctx) override;
  Decision on_percept(const Percept& p) override;
  void on_estop() override;
  [[nodiscard]] std::uint32_t cycles() const override { return cycles_; }
  [[nodiscard]] double trial_cost() const override { return trial_cost_; }

  [[nodiscard]] const Qlcs& learner() const { return learner_; }
  Qlcs& learner() { return learner_; }
  [[nodiscard]] const TaskSpec& task() const { return task_; }
  void set_observer(UpdateObserver* o) { observer_ = o; }

private:
  void credit(double cost, std::optional<std::uint32_t> next_state, bool terminal, const std::string& next_text);

  TaskSpec task_;
  Qlcs learner_;
  UpdateObserver* observer_;
  TrialContext ctx_{};
  std::uint32_t cycles_ = 0;
  double trial_cost_ = 0.0;
  std::optional<std::uint32_t> last_rule_;
  std::uint32_t last_state_ = 0;
  std::optional<std::uint32_t> previous_state_; ///< for the stall counter
  std::uint32_t stall_counter_ = 0;
};

} // namespace dqlcs
