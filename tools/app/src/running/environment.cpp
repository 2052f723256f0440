#include "dqlcs/app/running/environment.hpp"

#include "dqlcs/app/running/group.hpp"
#include "dqlcs/app/running/run.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <stdexcept>
#include <string>
#include <vector>

namespace dqlcs::app {

namespace {
/// The session and start of episode `trial`: past the plan's end, its last trial's again.
std::pair<std::uint32_t, std::uint32_t> episode(const dsl::ScenarioModel& m, std::uint32_t trial) {
  const auto [s, k] = m.plan.locate(std::min(trial, m.plan.trials()));
  return {s, m.plan.sessions[s].start_for(k)};
}

/// Whether an outside learner can play module `md`: it moves the robot and reads sensors only.
bool playable(const ModuleDef& md) {
  return md.actions && std::none_of(md.inputs.begin(), md.inputs.end(), [](const auto& in) { return in.from_module; });
}

/// "; module='approach' (or 'locate') would work": the modules an outside learner can play.
std::string playable_hint(const dsl::ScenarioModel& m) {
  std::vector<std::string> names;
  for (const auto& md : m.arch.modules)
    if (playable(md)) names.push_back("'" + md.name + "'");
  if (names.empty()) return "";
  const std::string others = fmt::format("{}", fmt::join(names.begin() + 1, names.end(), ", "));
  return fmt::format("; module={}{} would work", names.front(), others.empty() ? "" : " (or " + others + ")");
}

/// The module an outside learner plays: `name`, or the final session's driver.
std::uint32_t played_module(const dsl::ScenarioModel& m, const std::string& name) {
  std::optional<std::uint32_t> u;
  if (!name.empty()) {
    u = m.module_index(name);
    if (!u) {
      std::string names;
      for (const auto& md : m.arch.modules) names += (names.empty() ? "'" : ", '") + md.name + "'";
      throw std::invalid_argument(fmt::format("{}: no module is named '{}' (the modules: {})", m.file, name, names));
    }
  } else {
    u = m.plan.sessions.back().driver;
    if (!u)
      throw std::invalid_argument(
          fmt::format("{}: the final session is driven by the peers; name the module the learner plays{}", m.file,
                      playable_hint(m)));
  }
  const ModuleDef& md = m.arch.modules[*u];
  if (!md.actions)
    throw std::invalid_argument(fmt::format("{}: module '{}' has no actions = [...] to move the robot with{}", m.file,
                                            md.name, playable_hint(m)));
  for (const auto& in : md.inputs)
    if (in.from_module)
      throw std::invalid_argument(fmt::format("{}: module '{}' reads module '{}'; an outside learner plays a module "
                                              "that reads sensors only{}",
                                              m.file, md.name, m.arch.modules[in.module].name, playable_hint(m)));
  return *u;
}
} // namespace

Environment::Environment(dsl::ScenarioModel m, const EnvironmentSettings& settings) : m_(std::move(m)) {
  if (!m_.robots.empty())
    throw std::invalid_argument(fmt::format(
        "{}: a group of {} robots ([[robots]]) is a multi-agent environment, not one Env: use dqlcs.GroupEnv "
        "(PettingZoo's parallel API) or dqlcs.GroupAECEnv (agent by agent)",
        m_.file, m_.robots.size()));
  module_ = played_module(m_, settings.module);
  if (settings.compute) m_.world.timing.host_compute = *settings.compute;
  if (settings.seed) m_.set_seed(*settings.seed);
  world_ = std::make_unique<devices::RobotWorld>(m_.world);
  learner_ = std::make_unique<ExternalLearner>(m_.arch, module_, m_.learning);
}

void Environment::reset(std::optional<std::uint64_t> seed) {
  world_->abandon_trial();
  if (seed) {
    m_.set_seed(*seed);
    world_ = std::make_unique<devices::RobotWorld>(m_.world);
    trial_ = 0;
  }
  ++trial_;
  const auto [s, start] = episode(m_, trial_);
  if (trial_ == 1 || s != session_) learner_->begin_session(s, m_.plan.sessions[s]);
  session_ = s;
  result_.reset();
  world_->begin_trial({trial_, start, s}, *learner_);
  run_on();
}

void Environment::step(std::uint32_t action) {
  if (trial_ == 0) throw std::logic_error("step before reset: call reset() to begin an episode");
  if (result_) throw std::logic_error("step after the episode ended: call reset() to begin the next");
  world_->decide(learner_->choose(action));
  run_on();
}

void Environment::run_on() {
  if (world_->advance()) result_ = world_->end_trial();
}

std::optional<Outcome> Environment::outcome() const {
  if (!result_) return std::nullopt;
  return result_->outcome;
}

SimTime Environment::time() const {
  if (result_) return result_->duration;
  return world_->in_trial() ? world_->now() : SimTime{};
}

devices::Pose Environment::pose() const { return world_->in_trial() ? world_->pose_now() : world_->last_pose(); }

std::optional<devices::EstopContact> Environment::estop() const {
  if (!result_ || result_->outcome != Outcome::estop) return std::nullopt;
  return world_->last_estop();
}

GroupEnvironment::GroupEnvironment(dsl::ScenarioModel m, std::vector<std::string> played,
                                   std::optional<std::uint64_t> seed, devices::AwaitMode mode)
    : m_(std::move(m)), played_(std::move(played)), mode_(mode) {
  if (m_.robots.empty())
    throw std::invalid_argument(fmt::format("{}: one robot, no [[robots]] group: use Env", m_.file));
  module_ = played_module(m_, "");
  for (const auto& name : played_)
    if (std::none_of(m_.robots.begin(), m_.robots.end(), [&](const auto& r) { return r.name == name; }))
      throw std::invalid_argument(fmt::format("{}: no robot is named '{}'", m_.file, name));
  if (seed) m_.set_seed(*seed);
  build();
}

void GroupEnvironment::build() {
  world_ = std::make_unique<devices::GroupWorld>(group_model(m_));
  bus_modules_ = std::make_unique<BusModules>(m_);
  learners_.clear();
  builtin_.clear();
  for (std::size_t i = 0; i < m_.robots.size(); ++i) {
    const bool outside =
        played_.empty() || std::find(played_.begin(), played_.end(), m_.robots[i].name) != played_.end();
    const dsl::ScenarioModel& member = m_.member(i);
    if (outside) {
      // One Env's spaces for every played robot: a robot of its own plays a module of the same shape.
      const std::uint32_t u = &member == &m_ ? module_ : played_module(member, "");
      if (member.arch.condition_bits(u) != m_.arch.condition_bits(module_) ||
          member.arch.modules[u].output_bits != m_.arch.modules[module_].output_bits)
        throw std::invalid_argument(fmt::format(
            "{}: robot '{}' has a learner of its own whose module '{}' reads {} bits and writes {}, not {} and {} "
            "as the scenario's: an outside learner plays robots of one shape",
            m_.file, m_.robots[i].name, member.arch.modules[u].name, member.arch.condition_bits(u),
            member.arch.modules[u].output_bits, m_.arch.condition_bits(module_), m_.arch.modules[module_].output_bits));
      learners_.push_back(std::make_unique<ExternalLearner>(member.arch, u, member.learning));
      builtin_.push_back(nullptr);
    } else {
      dsl::ScenarioModel own = member;
      own.set_seed(m_.member_seed(i));
      learners_.push_back(nullptr);
      builtin_.push_back(std::make_unique<DqlcsAgent>(make_agent(own)));
    }
  }
  results_.assign(m_.robots.size(), std::nullopt);
  trial_ = 0;
  clock_ = SimTime{};
}

void GroupEnvironment::reset(std::optional<std::uint64_t> seed) {
  if (world_->in_trial()) build(); // a group trial dropped halfway: the world and learners anew
  if (seed) {
    m_.set_seed(*seed);
    build();
  }
  if (trial_ > 0) clock_ += world_->last_duration();
  ++trial_;
  const auto [s, start] = episode(m_, trial_);
  std::vector<devices::MemberTurn> turns;
  for (std::size_t i = 0; i < m_.robots.size(); ++i) {
    Agent* agent = learners_[i] ? static_cast<Agent*>(learners_[i].get()) : builtin_[i].get();
    if (trial_ == 1 || s != session_) agent->begin_session(s, m_.plan.sessions[s]);
    turns.push_back(member_turn(m_.robots[i], {trial_, start, s}, clock_, agent,
                                builtin_[i] ? bus_modules_->exchange(i, *builtin_[i]) : nullptr));
    turns.back().awaits = learners_[i] != nullptr;
  }
  session_ = s;
  results_.assign(m_.robots.size(), std::nullopt);
  world_->begin_trial(turns, mode_);
  run_on();
}

void GroupEnvironment::step(std::size_t member, std::uint32_t action) {
  if (trial_ == 0) throw std::logic_error("step before reset: call reset() to begin an episode");
  if (!world_->in_trial()) throw std::logic_error("step after the episode ended: call reset() to begin the next");
  if (!awaiting(member))
    throw std::logic_error(fmt::format("robot '{}' is not awaiting a decision",
                                       member < size() ? m_.robots[member].name : std::to_string(member)));
  world_->decide(member, learners_[member]->choose(action));
  if (!world_->awaiting()) run_on(); // in a round, on once the last robot asking has its decision
}

void GroupEnvironment::run_on() {
  if (world_->advance()) return; // a played robot asks: only ExternalLearners await
  results_ = world_->end_trial();
}

std::optional<TrialResult> GroupEnvironment::result(std::size_t i) const {
  return world_->in_trial() ? world_->member_result(i) : results_[i];
}

} // namespace dqlcs::app
