#pragma once
// What the compiled module's source files share (module.cpp binds the rest).
#include "dqlcs/app/running/environment.hpp"
#include "dqlcs/dsl/scenario.hpp"

#include <cstdint>
#include <optional>
#include <string>

#include <pybind11/pybind11.h>

namespace dqlcs::python {

/// A compiled scenario, opaque to Python but for what it names (dqlcs.load_scenario).
struct Scenario {
  dsl::ScenarioModel model;
};

/// An Env's or a VectorEnv's settings from Python's arguments: compute_s checked (0 to 60 s).
app::EnvironmentSettings environment_settings(const std::string& module, std::optional<double> compute_s,
                                              std::optional<std::uint64_t> seed);

/// dqlcs._dqlcs.VectorEnvironment (vector.cpp).
void bind_vector(pybind11::module_& mod);
/// dqlcs._dqlcs.metrics and compare_samples (measure.cpp).
void bind_measure(pybind11::module_& mod);

} // namespace dqlcs::python
