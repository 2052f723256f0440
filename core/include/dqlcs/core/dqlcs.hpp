#pragma once
// The Distributed Q-learning Classifier System (§4.2, §5.3): learning modules (QLCSs) in a graph.
// A module's condition is the concatenation of its inputs — sensor bits from the decoded message,
// or the action strings other modules chose this cycle. The mediator splits the message among
// the modules, runs them inputs-first, routes the driving module's action to the robot and
// distributes the reinforcement.
//   monolithic (§6.1): one module on sensors that drives the robot;
//   DOL (§4.2.3): thinkers on sensors, a combiner on their outputs that drives the robot; more
//     layers when a module's inputs are other combiners;
//   Peer (§4.2.2): several modules on the same input each nominate an action; the mediator picks
//     one and reinforces only its nominator.
// Sessions (§4.2.3.4, §6.2) say which module drives, which learn, from which cost and goal.
#include "dqlcs/core/agent.hpp"
#include "dqlcs/core/experiment.hpp"
#include "dqlcs/core/learner.hpp"
#include "dqlcs/core/qlcs.hpp"
#include "dqlcs/core/sharing.hpp"
#include "dqlcs/core/task.hpp"

#include <optional>
#include <span>
#include <string>
#include <vector>

namespace dqlcs {

/// Where condition bits come from: a decoded sensor value, or another module's action string.
struct ModuleInput {
  bool from_module = false;
  SensorRef sensor;         ///< when !from_module
  std::uint32_t module = 0; ///< when from_module
};

/// What a module tells the modules that read it (§5.3.1, §7: the thinker's string length).
enum class Message : std::uint8_t {
  action,               ///< its chosen action string (the thesis)
  action_and_condition, ///< the action string, then the condition it was chosen in (ours): wider, unaliased
};

struct ModuleDef {
  std::string name;
  std::vector<ModuleInput> inputs;         ///< condition bits, in this order (§5.3.1)
  std::uint8_t range_bits = 3;             ///< width of a sensor range input
  std::uint8_t output_bits = 0;            ///< action string width
  Message message = Message::action;       ///< what the modules reading it get
  std::optional<ActionCodec> actions;      ///< robot-action tables, when the module can drive the robot
  LearnerKind learner = LearnerKind::qlcs; ///< its credit scheme
  QlcsParams params;                       ///< a QLCS module's, as declared (a session may freeze the module)
  BbaModuleParams bba;                     ///< a bucket-brigade module's
  XcsModuleParams xcs;                     ///< an XCS module's
  bool cover = false;                      ///< start with no rules, cover each unseen state (XCS always)
  /// Whether the module learns at all, as declared (a session may still freeze it).
  [[nodiscard]] bool learns() const {
    return learner == LearnerKind::qlcs ? params.learning
        : learner == LearnerKind::bba   ? bba.economy.learning
                                        : xcs.learning;
  }
  /// The QLCS's or the bucket brigade's rule discovery (XCS's is its own: XcsParams).
  [[nodiscard]] const RuleDiscovery& discovery() const {
    return learner == LearnerKind::bba ? bba.economy.discovery : params.discovery;
  }
  /// Whether its list stays every rule in classifier order (rules = "all" and no genetic step).
  [[nodiscard]] bool enumerated() const { return learner != LearnerKind::xcs && !cover && discovery().ga_period == 0; }
};

/// Peer architecture (§4.2.2): members nominate, the mediator chooses.
struct PeerGroup {
  std::vector<std::uint32_t> members;
  double epsilon = 0.1; ///< the mediator picks a random nomination with this probability
};

struct Architecture {
  std::vector<ModuleDef> modules;
  std::optional<PeerGroup> peer;
  /// Bits of one input of module m: a module's message, or a sensor (sensor_width).
  [[nodiscard]] std::uint8_t width(const ModuleDef& m, const ModuleInput& in) const {
    return in.from_module ? message_bits(in.module) : sensor_width(in.sensor, m.range_bits);
  }
  [[nodiscard]] std::uint8_t condition_bits(std::uint32_t module) const;
  /// Width of module m's message: its action string, plus its condition with action_and_condition.
  [[nodiscard]] std::uint8_t message_bits(std::uint32_t module) const;
  /// Module m's message when it chose `action` in condition `state`.
  [[nodiscard]] std::uint32_t message(std::uint32_t module, std::uint32_t state, std::uint32_t action) const;
  /// Module m's condition-space state (§5.3.1-§5.3.2): its inputs' values concatenated in the
  /// order chosen, the first input leftmost; `outputs` holds each module's current message.
  [[nodiscard]] std::uint32_t encode(std::uint32_t module, const Percept& p,
                                     const std::vector<std::uint32_t>& outputs) const;
  /// The value of module m's i-th input within one of its states (the inverse of encode).
  [[nodiscard]] std::uint32_t field(std::uint32_t module, std::uint32_t state, std::size_t i) const;
  /// The modules `root` depends on, itself last, inputs before the modules that read them.
  [[nodiscard]] std::vector<std::uint32_t> closure(std::uint32_t root) const;
};

/// §5.3.5's stall counter: consecutive cycles in which the decoded sensor values a set of
/// modules read repeated; a change resets it to 0.
class StallCounter {
public:
  void reset() {
    has_previous_ = false;
    count_ = 0;
  }
  /// The count after this cycle's percept, for the sensors `modules` read (in their order).
  std::uint32_t next(const Architecture& a, std::span<const std::uint32_t> modules, const Percept& p);

private:
  std::vector<std::uint32_t> previous_; ///< last cycle's values (when has_previous_)
  std::vector<std::uint32_t> current_;  ///< this cycle's: the two swap, so a cycle allocates nothing
  bool has_previous_ = false;
  std::uint32_t count_ = 0;
};

/// How a session's reinforcement reaches its learning modules.
enum class Credit : std::uint8_t {
  holistic, ///< every module gets the whole system's cost (§4.2.3.4)
  routed,   ///< reward vector (ours, §7): each term goes to the modules it names; the driver gets the sum
};

/// What the learners do in one session of the plan (§4.2.3.4, §6.2; the plan's Session says
/// which module drives): which learn, how the frozen ones choose, how the cost is credited, the task's costs
/// and goal, and the cycle limit. The agent holds one a session, in the plan's order.
struct SessionLearning {
  std::vector<bool> learns{}; ///< per module
  bool frozen_greedy = true;  ///< modules that do not learn select their lowest-Q rule (ε = 0)
  /// How modules that do not learn break ties among their lowest-Q rules (first: the thesis).
  TieBreak frozen_ties = TieBreak::first;
  /// Seeds TieBreak::fixed_random's draws, per module (stream_seed(freeze_seed, module name));
  /// set from the scenario seed and the session's name by whoever builds the agent.
  std::uint64_t freeze_seed = 0;
  Credit credit = Credit::holistic;
  /// Delegation (ours, a shaping method between holistic and modular, §7): each cycle, with this
  /// probability (drawn from the mediator's stream; no draw at 0), one of `delegates` — modules
  /// the driver reads that have robot actions — moves the robot with its own action instead of
  /// the driver. Then each of `delegates` is credited only for the cycles its action moved the
  /// robot, and the driver only for the cycles it drove: no module is charged for a move it did
  /// not choose.
  double delegate = 0.0;
  std::vector<std::uint32_t> delegates{};
  CostModel costs{};
  GoalTest goal{};
  std::uint32_t max_cycles = 50; ///< at most this many actions a trial (§6.1)
};

class DqlcsAgent final : public Agent, public ClassifierExchange {
public:
  /// `learners[i]` is module i's learner; `mediator` draws the Peer mediator's choices.
  DqlcsAgent(Architecture arch, std::vector<SessionLearning> sessions, std::vector<ModuleLearner> learners,
             RngStream mediator, UpdateObserver* observer = nullptr);

  /// Session `index`: `session.driver` drives, `sessions[index]` says who learns and how.
  /// Must come before the first trial.
  void begin_session(std::uint32_t index, const Session& session) override;
  void begin_trial(const TrialContext& ctx) override;
  Decision on_percept(const Percept& p) override;
  void on_estop() override;
  [[nodiscard]] std::uint32_t cycles() const override { return cycles_; }
  [[nodiscard]] double trial_cost() const override { return trial_cost_; }

  [[nodiscard]] const Architecture& architecture() const { return arch_; }
  [[nodiscard]] const std::vector<SessionLearning>& sessions() const { return sessions_; }
  [[nodiscard]] const std::vector<ModuleLearner>& learners() const { return learners_; }
  std::vector<ModuleLearner>& learners() { return learners_; }
  void set_observer(UpdateObserver* o) { observer_ = o; }
  /// Every random stream of the learners and the mediator, by the name it was seeded from; between
  /// trials they and the rule bases are all the agent carries from one trial to the next.
  NamedStreams random_streams();

  /// Gaff's DLCS (§4.2.1, sharing.hpp): up to `m` best classifiers of each module, the lowest Q
  /// of a Q-learning module's, the strongest of a bucket brigade's.
  [[nodiscard]] std::vector<SharedClassifier> offer(std::uint32_t m) const override;
  /// Merges into module c.module when it is a module of the same learner and shape that learns in
  /// the session; a module that does not learn now keeps its list (kept).
  MergeOutcome take(const SharedClassifier& c, MergeRule rule) override;

private:
  struct Pending {
    std::uint32_t rule;
    std::uint32_t state;
    std::string sensors = {}; ///< with an observer: the raw sensor bits behind `state`
    std::string inputs = {};  ///< with an observer: each module input's string, "approach=00 locate=01"
  };
  /// Pending{rule, state} plus, when an observer is set, what the condition stood for.
  Pending pending_for(std::uint32_t module, std::uint32_t rule, std::uint32_t state, const Percept& p) const;
  /// The raw sensor bits module m's condition is made from, through any modules it reads (§4.2.3).
  std::string raw_sensors(std::uint32_t module, const Percept& p) const;
  std::uint32_t encode(std::uint32_t module, const Percept& p) const;
  double cost_for(std::uint32_t module, const Percept& p, double total) const;
  /// The trajectory row of module m's update of its choice `pending` (the values before and
  /// after are the learner's to fill).
  UpdateRecord update_record(std::uint32_t module, const Pending& pending, std::string action, double cost,
                             std::optional<std::uint32_t> next_state, bool terminal) const;
  void credit(std::uint32_t module, double cost, std::optional<std::uint32_t> next_state, bool terminal);
  [[nodiscard]] bool drives(std::uint32_t module) const;
  /// Module m's choice of this cycle will not be executed or credited.
  void drop(std::uint32_t module);
  /// Hands an XCS module's update of an action set to the observer, as a trajectory row.
  void observe(std::uint32_t module, const XcsUpdate& u);
  /// Hands a bucket-brigade tick's births, deaths and accounts to the observer.
  void observe(std::uint32_t module, std::uint32_t cycle, const BbaTick& t);
  void observe(std::uint32_t module, std::uint32_t cycle, EconomyRecord::Event e, const BbaEntry& a, bool won);

  Architecture arch_;
  std::vector<SessionLearning> sessions_;
  std::vector<ModuleLearner> learners_;
  RngStream mediator_;
  UpdateObserver* observer_;
  std::uint32_t session_ = 0;
  std::optional<std::uint32_t> driver_{};       ///< the current session's (Session::driver)
  bool in_session_ = false;                     ///< begin_session has been called
  std::vector<std::uint32_t> order_;            ///< active modules, inputs first
  std::vector<std::uint32_t> sensors_seen_;     ///< stall-counter state: the active sensor inputs' values
  std::vector<std::optional<Pending>> pending_; ///< per module: the rule chosen last cycle, to credit
  /// Per XCS module, with an observer: the row of its last rewarded step, until XCS updates that
  /// step's action set (at the next step's choice, or at once when the trial ended).
  std::vector<std::optional<UpdateRecord>> xcs_books_;
  std::vector<std::uint32_t> output_;  ///< per module: the action string chosen this cycle
  std::vector<std::uint32_t> message_; ///< per module: what it tells its readers this cycle
  std::vector<std::uint32_t> state_;   ///< per module: its condition this cycle (no allocation a cycle)
  TrialContext ctx_{};
  std::uint32_t cycles_ = 0;
  double trial_cost_ = 0.0;
  StallCounter stall_;
};

} // namespace dqlcs
