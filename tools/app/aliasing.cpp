#include "aliasing.hpp"

#include <map>
#include <memory>
#include <set>

namespace dqlcs::app {
namespace {

class AliasingProbe final : public RunProbe {
public:
  AliasingProbe(std::string driver, std::uint32_t first, std::uint32_t late)
      : driver_(std::move(driver)), first_(first), late_(late) {}
  void on_update(const UpdateRecord& r) override {
    if (r.trial < first_ || *r.module != driver_) return;
    stands_for_[r.condition].insert(r.sensors);
    if (r.trial >= late_) late_conditions_.push_back(r.condition);
  }
  std::vector<double> values(const dsl::ScenarioModel& /*m*/, const RunResult& /*r*/) override {
    std::set<std::string> raw;
    for (const auto& [condition, states] : stands_for_) raw.insert(states.begin(), states.end());
    std::size_t aliased = 0;
    for (const auto& c : late_conditions_) aliased += stands_for_.at(c).size() > 1;
    const double share =
        late_conditions_.empty() ? 0.0 : static_cast<double>(aliased) / static_cast<double>(late_conditions_.size());
    return {share, static_cast<double>(raw.size()), static_cast<double>(stands_for_.size())};
  }

private:
  std::string driver_;
  std::uint32_t first_, late_; ///< global trial numbers: the final session's first, and its last-N's first
  std::map<std::string, std::set<std::string>> stands_for_;
  std::vector<std::string> late_conditions_;
};

} // namespace

std::string aliasing_meaning(const std::string& column) {
  if (column == "probe.aliased_decisions")
    return "share of the final session's last-N driver decisions made in a condition that stood for two or more "
           "raw sensor states";
  if (column == "probe.raw_states") return "raw sensor states the final session's driver decided in";
  if (column == "probe.conditions") return "driver conditions those raw states fell into";
  return {};
}

ProbeSpec aliasing_probe(const dsl::ScenarioModel& m, std::uint32_t last) {
  const auto final_session = static_cast<std::uint32_t>(m.plan.sessions.size() - 1);
  const Session& s = m.plan.sessions[final_session];
  if (!s.driver) return {};
  bool reads_modules = false;
  for (const auto& in : m.arch.modules[*s.driver].inputs) reads_modules = reads_modules || in.from_module;
  if (!reads_modules) return {};
  const auto [first, end] = m.plan.span(final_session);
  const std::uint32_t late = end + 1 > first + last ? end + 1 - last : first;
  ProbeSpec spec;
  spec.names = kAliasingColumns;
  spec.higher_is_better = {false, true, true}; // more conditions: more the combiner can tell apart
  spec.make = [driver = m.arch.modules[*s.driver].name, first = first, late] {
    return std::make_unique<AliasingProbe>(driver, first, late);
  };
  return spec;
}

} // namespace dqlcs::app
