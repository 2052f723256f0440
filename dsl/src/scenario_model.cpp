// The compiled ScenarioModel's look-ups: member seeds, modules by name, consumers, condition and
// action readings.
#include "dqlcs/dsl/scenario.hpp"

#include <fmt/format.h>

namespace dqlcs::dsl {

std::uint64_t ScenarioModel::member_seed(std::size_t i) const {
  if (i < robots.size() && robots[i].seed) return *robots[i].seed;
  return i == 0 ? seed : stream_seed(seed, "robot." + robots[i].name);
}

std::optional<std::uint32_t> ScenarioModel::module_index(std::string_view n) const {
  for (std::uint32_t i = 0; i < arch.modules.size(); ++i)
    if (arch.modules[i].name == n) return i;
  return std::nullopt;
}

std::vector<std::uint32_t> ScenarioModel::consumers(std::uint32_t m) const {
  std::vector<std::uint32_t> out;
  for (std::uint32_t u = 0; u < arch.modules.size(); ++u)
    for (const auto& in : arch.modules[u].inputs)
      if (in.from_module && in.module == m) {
        out.push_back(u);
        break;
      }
  return out;
}

std::uint32_t ScenarioModel::field(std::uint32_t m, std::uint32_t state, std::size_t i) const {
  return arch.field(m, state, i);
}

std::string ScenarioModel::condition_reading(std::uint32_t m, std::uint32_t state) const {
  const ModuleDef& md = arch.modules[m];
  const ModuleInfo& mi = info[m];
  auto value_text = [&](std::size_t i) {
    const std::uint32_t v = field(m, state, i);
    return md.inputs[i].from_module ? bit_string(v, arch.width(md, md.inputs[i])) : std::to_string(v);
  };
  if (auto it = mi.condition_labels.find(state); it != mi.condition_labels.end()) return it->second;
  std::string cond;
  if (!mi.condition_template.empty()) {
    cond = mi.condition_template;
    for (std::size_t i = 0; i < mi.input_names.size(); ++i) {
      const std::string key = "{" + mi.input_names[i] + "}";
      const std::string value = value_text(i);
      for (auto p = cond.find(key); p != std::string::npos; p = cond.find(key, p)) cond.replace(p, key.size(), value);
    }
    return cond;
  }
  for (std::size_t i = 0; i < mi.input_names.size(); ++i)
    cond += fmt::format("{}{} {} {}", i == 0 ? "" : " and ", mi.input_names[i], md.inputs[i].from_module ? "says" : "=",
                        value_text(i));
  return cond;
}

std::string ScenarioModel::action_reading(std::uint32_t m, std::uint32_t action) const {
  const ModuleDef& md = arch.modules[m];
  return md.actions ? md.actions->label(action) : "output " + bit_string(action, md.output_bits);
}

std::string ScenarioModel::interpretation(std::uint32_t m, std::uint32_t state, std::uint32_t action) const {
  return fmt::format("If {}, {}", condition_reading(m, state), action_reading(m, action));
}

} // namespace dqlcs::dsl
