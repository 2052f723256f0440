#pragma once
// What the compiled module's source files share (module.cpp binds the rest).
#include "dqlcs/dsl/scenario.hpp"

#include <pybind11/pybind11.h>

namespace dqlcs::python {

/// A compiled scenario, opaque to Python but for what it names (dqlcs.load_scenario).
struct Scenario {
  dsl::ScenarioModel model;
};

/// dqlcs._dqlcs.VectorEnvironment (vector.cpp).
void bind_vector(pybind11::module_& mod);
/// dqlcs._dqlcs.metrics and compare_samples (measure.cpp).
void bind_measure(pybind11::module_& mod);

} // namespace dqlcs::python
