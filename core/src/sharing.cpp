#include "dqlcs/core/sharing.hpp"

#include <algorithm>
#include <numeric>

namespace dqlcs {

const char* merge_rule_name(MergeRule r) {
  switch (r) {
  case MergeRule::replace_if_better: return "replace_if_better";
  case MergeRule::average: return "average";
  case MergeRule::adopt_unvisited: return "adopt_unvisited";
  }
  return "?";
}

SharingCounters& SharingCounters::operator+=(const SharingCounters& o) {
  offered += o.offered;
  received += o.received;
  merged += o.merged;
  kept += o.kept;
  unmatched += o.unmatched;
  return *this;
}

std::vector<SharedClassifier> best_classifiers(const RuleBase& rules, std::uint32_t module, std::uint32_t m) {
  std::vector<std::size_t> visited;
  for (std::size_t i = 0; i < rules.size(); ++i)
    if (rules[i].visits > 0) visited.push_back(i);
  std::stable_sort(visited.begin(), visited.end(),
                   [&](std::size_t a, std::size_t b) { return rules[a].q < rules[b].q; });
  if (visited.size() > m) visited.resize(m);
  std::vector<SharedClassifier> out;
  for (const std::size_t i : visited)
    out.push_back({module, rules[i].condition, rules[i].action, rules.action_bits(), rules[i].q, rules[i].visits});
  return out;
}

MergeOutcome merge_classifier(RuleBase& rules, const SharedClassifier& c, MergeRule rule) {
  for (std::size_t i = 0; i < rules.size(); ++i) {
    Classifier& own = rules[i];
    if (own.action != c.action || own.condition.care != c.condition.care || own.condition.bits != c.condition.bits ||
        own.condition.length != c.condition.length)
      continue;
    const bool unvisited = own.visits == 0;
    double q = own.q;
    switch (rule) {
    case MergeRule::replace_if_better: q = unvisited || c.q < own.q ? c.q : own.q; break;
    case MergeRule::average: q = unvisited ? c.q : 0.5 * (own.q + c.q); break;
    case MergeRule::adopt_unvisited: q = unvisited ? c.q : own.q; break;
    }
    if (q == own.q) return MergeOutcome::kept;
    own.q = q;
    return MergeOutcome::merged;
  }
  return MergeOutcome::unmatched;
}

} // namespace dqlcs
