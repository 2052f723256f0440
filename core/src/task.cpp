#include "dqlcs/core/task.hpp"

#include <algorithm>
#include <cassert>

namespace dqlcs {

std::uint32_t sensor_value(const Percept& p, SensorRef s) {
  assert(s.group < p.group_count);
  const GroupReading& g = p.groups[s.group];
  switch (s.kind) {
  case SensorKind::range: return g.range;
  case SensorKind::goal1: return g.goal1 ? 1U : 0U;
  case SensorKind::goal2: return g.goal2 ? 1U : 0U;
  case SensorKind::obstacle: return g.obstacle ? 1U : 0U;
  }
  return 0;
}

double PenaltyTerm::cost(const Percept& p) const {
  const std::uint32_t v = sensor_value(p, sensor);
  if (kind == Kind::per_unit) return amount * static_cast<double>(v);
  return v == value ? amount : 0.0;
}

double CostModel::cost(const Percept& p) const {
  double c = 0.0;
  for (const auto& t : terms) c += t.cost(p);
  return c;
}

double CostModel::cost_for(const Percept& p, std::uint32_t module) const {
  double c = 0.0;
  for (const auto& t : terms)
    if (std::find(t.modules.begin(), t.modules.end(), module) != t.modules.end()) c += t.cost(p);
  return c;
}

bool GoalTest::reached(const Percept& p) const {
  for (const auto& c : clauses) {
    const std::uint32_t v = sensor_value(p, c.sensor);
    if (v < c.lo || v > c.hi) return false;
  }
  return !clauses.empty();
}

std::uint8_t ActionTable::bits() const {
  std::uint8_t b = 0;
  while ((std::size_t{1} << b) < entries.size()) ++b;
  return b;
}

std::uint8_t ActionCodec::bits() const {
  return static_cast<std::uint8_t>((rotation ? rotation->bits() : 0) + (translation ? translation->bits() : 0));
}

RobotAction ActionCodec::decode(std::uint32_t action) const {
  RobotAction out;
  const std::uint8_t tbits = translation ? translation->bits() : 0;
  if (rotation) {
    const std::uint32_t i = action >> tbits;
    assert(i < rotation->entries.size());
    out.commands[out.count++] = rotation->entries[i].command;
  }
  if (translation) {
    const std::uint32_t i = action & ((1U << tbits) - 1U);
    assert(i < translation->entries.size());
    out.commands[out.count++] = translation->entries[i].command;
  }
  return out;
}

std::string ActionCodec::label(std::uint32_t action) const {
  const std::uint8_t tbits = translation ? translation->bits() : 0;
  std::string s;
  if (rotation) s = rotation->entries[action >> tbits].label;
  if (translation) {
    if (!s.empty()) s += ", ";
    s += translation->entries[action & ((1U << tbits) - 1U)].label;
  }
  return s;
}

} // namespace dqlcs
