// dqlcs.metrics and dqlcs.compare_samples: the measurement layer for a learner of your own (#51).
// Its trials are scored with the metrics dqlcs sweep gives a built-in learner (seeds.csv's
// columns, metrics.hpp), and two samples over seeds are compared as dqlcs compare does (median
// [IQR], Mann-Whitney U, Vargha-Delaney A12 with a bootstrap interval, stats.hpp).
#include "bindings.hpp"

#include "dqlcs/app/measure/metrics.hpp"
#include "dqlcs/core/stats.hpp"

#include <fmt/format.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <cmath>
#include <limits>
#include <string>
#include <tuple>
#include <vector>

namespace py = pybind11;
using namespace dqlcs;

namespace {

Outcome outcome_named(const std::string& name) {
  for (const Outcome o : {Outcome::goal, Outcome::timeout, Outcome::estop, Outcome::link_failure, Outcome::breakdown})
    if (to_string(o) == name) return o;
  throw py::value_error(fmt::format("outcome '{}' is not one of goal, timeout, estop, link_failure, breakdown", name));
}

/// One trial an outside learner ran: (cycles, outcome, sim_time_ns, cost).
using TrialRow = std::tuple<std::int64_t, std::string, std::int64_t, double>;

/// seeds.csv's columns for `rows`, scored as the plan's trials 1..n (the plan cut or stretched to
/// n trials as `--trials` does): NaN where a metric does not apply, +inf for "never reached".
py::dict metrics(const python::Scenario& s, const std::vector<TrialRow>& rows, std::uint32_t last, double criterion) {
  if (rows.empty()) throw py::value_error("metrics takes one trial at least");
  if (!std::isfinite(criterion) || criterion <= 0.0)
    throw py::value_error(fmt::format("criterion {} must be a positive number of cycles", criterion));
  dsl::ScenarioModel m = s.model;
  m.plan.resize(static_cast<std::uint32_t>(rows.size()));
  app::MetricSettings settings;
  settings.last = last;
  settings.criterion = criterion;
  if (const std::string why = app::last_n_error(m, last); !why.empty())
    throw py::value_error(fmt::format("last {}: {}", last, why));
  std::vector<TrialRecord> trials;
  for (std::size_t k = 0; k < rows.size(); ++k) {
    const auto& [cycles, outcome, ns, cost] = rows[k];
    if (cycles < 0 || cycles > std::numeric_limits<std::uint32_t>::max())
      throw py::value_error(fmt::format("trial {}: cycles {} is not a count", k + 1, cycles));
    if (ns < 0) throw py::value_error(fmt::format("trial {}: sim_time_ns {} is negative", k + 1, ns));
    if (!std::isfinite(cost)) throw py::value_error(fmt::format("trial {}: cost {} is not finite", k + 1, cost));
    TrialRecord t;
    t.trial = static_cast<std::uint32_t>(k + 1);
    const auto [session, in_session] = m.plan.locate(t.trial);
    t.session = session;
    t.start_index = m.plan.sessions[session].start_for(in_session);
    t.result = {outcome_named(outcome), static_cast<std::uint32_t>(cycles), SimTime::from_ns(ns), cost};
    trials.push_back(t);
  }
  const auto names = app::metric_columns(m, settings).names;
  const auto values = app::run_metrics(m, trials, settings);
  py::dict d;
  for (std::size_t i = 0; i < names.size(); ++i) d[py::str(names[i])] = values[i];
  return d;
}

std::vector<double> sample(const py::array_t<double, py::array::c_style | py::array::forcecast>& a, const char* name) {
  if (a.ndim() != 1) throw py::value_error(fmt::format("{} must be one-dimensional, not of shape {}", name, a.ndim()));
  std::vector<double> v(a.data(), a.data() + a.size());
  if (v.empty()) throw py::value_error(fmt::format("{} is empty", name));
  for (std::size_t i = 0; i < v.size(); ++i)
    if (std::isnan(v[i]) || v[i] == -std::numeric_limits<double>::infinity())
      throw py::value_error(
          fmt::format("{}[{}] is {}: a sample holds numbers, +inf for \"never reached\"", name, i, v[i]));
  return v;
}

py::dict summary(const std::vector<double>& v) {
  const Summary s = summarize(v);
  py::dict d;
  d["n"] = s.n;
  d["median"] = s.median;
  d["q1"] = s.q1;
  d["q3"] = s.q3;
  d["mean"] = s.mean;
  return d;
}

/// a against b, as dqlcs compare compares two scenarios' values over seeds.
py::dict compare_samples(const py::array_t<double, py::array::c_style | py::array::forcecast>& a_in,
                         const py::array_t<double, py::array::c_style | py::array::forcecast>& b_in,
                         std::uint32_t resamples, std::uint64_t seed) {
  const std::vector<double> a = sample(a_in, "a"), b = sample(b_in, "b");
  if (resamples < 100 || resamples > 1'000'000)
    throw py::value_error(fmt::format("resamples {} must be from 100 to 1000000", resamples));
  const MannWhitney t = mann_whitney(a, b);
  RngStream a12_rng(seed, "compare_samples.a12"), difference_rng(seed, "compare_samples.median_difference");
  const Interval a12_ci = bootstrap_a12_ci(a, b, resamples, a12_rng);
  const Interval difference_ci = bootstrap_median_difference_ci(a, b, resamples, difference_rng);
  py::dict d;
  d["a"] = summary(a);
  d["b"] = summary(b);
  d["u"] = t.u;
  d["p"] = t.p;
  d["exact"] = t.exact;
  d["a12"] = t.a12;
  d["a12_ci"] = py::make_tuple(a12_ci.lo, a12_ci.hi);
  d["magnitude"] = std::string(a12_magnitude(t.a12));
  d["median_difference"] = summarize(a).median - summarize(b).median;
  d["difference_ci"] = py::make_tuple(difference_ci.lo, difference_ci.hi);
  return d;
}

} // namespace

namespace dqlcs::python {

void bind_measure(py::module_& mod) {
  mod.def("metrics", &metrics, py::arg("scenario"), py::arg("rows"), py::arg("last"), py::arg("criterion"));
  mod.def("compare_samples", &compare_samples, py::arg("a"), py::arg("b"), py::arg("resamples"), py::arg("seed"));
}

} // namespace dqlcs::python
