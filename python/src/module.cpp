// dqlcs._dqlcs: the compiled half of the Python package (python/dqlcs/ is the other). It loads
// scenarios, steps the timed world for an outside learner (app::Environment) and hands out the
// random streams the built-in learners draw from. What Python sees of the world is what the
// host computer sees: decoded sensor bytes, the costs of Table 6.1, simulated time.
#include "bindings.hpp"

#include "dqlcs/app/measure/compare.hpp"
#include "dqlcs/app/measure/metrics.hpp"
#include "dqlcs/app/measure/sweep.hpp"
#include "dqlcs/app/output/output_dir.hpp"
#include "dqlcs/app/output/text.hpp"
#include "dqlcs/app/running/environment.hpp"
#include "dqlcs/app/running/group.hpp"
#include "dqlcs/app/running/run.hpp"
#include "dqlcs/app/version.hpp"
#include "dqlcs/dsl/scenario.hpp"
#include "dqlcs/dsl/shipped.hpp"

#include <fmt/format.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cmath>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

namespace py = pybind11;
using namespace dqlcs;

namespace {

/// A scenario that failed to load: every located message, as the CLI prints them.
struct ScenarioError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

using python::Scenario;

/// Loads `path` with `overrides` (key, value text) applied, as `dqlcs run --set key=value` does.
Scenario load(const std::string& path, const std::vector<std::pair<std::string, std::string>>& overrides) {
  std::vector<dsl::Override> list;
  for (const auto& [key, value] : overrides) list.push_back({key, value});
  auto r = dsl::load_scenario_file(path, list);
  if (r.ok()) return Scenario{std::move(*r.value)};
  std::string text;
  for (auto& e : r.errors) {
    // An error about what an override put in the scenario names the override it came from.
    if (const std::uint32_t k = e.loc.override_index; k > 0 && k <= overrides.size())
      e.message += fmt::format(" (from overrides['{}'] = {})", overrides[k - 1].first, overrides[k - 1].second);
    text += (text.empty() ? "" : "\n") + e.to_string();
  }
  throw ScenarioError(text);
}

py::dict reading(const GroupReading& g) {
  py::dict d;
  d["range"] = g.range;
  d["goal1"] = g.goal1;
  d["goal2"] = g.goal2;
  d["obstacle"] = g.obstacle;
  return d;
}

/// The decoded packet, a dict a sensor group (in packet order, by the group's name).
py::dict packet(const dsl::ScenarioModel& m, const Percept& p) {
  py::dict d;
  for (std::size_t i = 0; i < p.group_count; ++i) d[py::str(m.world.robot.groups[i].name)] = reading(p.groups[i]);
  return d;
}

/// The module's condition as its bits, the first input's leftmost (a condition string's order).
/// A state of module `u` as condition_label takes it: 0 to 2^bits - 1, or ValueError saying so.
std::uint32_t checked_state(const dsl::ScenarioModel& m, std::uint32_t u, std::int64_t s) {
  const std::uint8_t width = m.arch.condition_bits(u);
  const std::int64_t states = std::int64_t{1} << width;
  if (s < 0 || s >= states)
    throw py::value_error(fmt::format("condition_label({}): a state of module '{}' is 0 to {} ({} condition bits)", s,
                                      m.arch.modules[u].name, states - 1, width));
  return static_cast<std::uint32_t>(s);
}

py::array_t<std::int8_t> bits(std::uint32_t state, std::uint8_t width) {
  py::array_t<std::int8_t> a(width);
  auto v = a.mutable_unchecked<1>();
  for (std::uint8_t i = 0; i < width; ++i) v(i) = static_cast<std::int8_t>((state >> (width - 1 - i)) & 1U);
  return a;
}

/// What the E-stop came close to, as a record of fixed keys and types: `tripped` says whether it
/// applies; when not, the object is "" and the point 0 (a vector env batches every key).
py::dict estop_record(const std::optional<devices::EstopContact>& c) {
  py::dict d;
  d["tripped"] = c.has_value();
  d["object"] = c ? c->object : std::string();
  d["x_m"] = c ? c->point.x() : 0.0;
  d["y_m"] = c ? c->point.y() : 0.0;
  return d;
}

/// What Env's info holds after a reset or step (docs/python.md), made as a step can afford it
/// (#51: a Python loop of Env.step at half the native rate or better): the keys are Python strings
/// made once, and so are the module's action labels, its condition readings (as each state first
/// occurs) and the session and group names, so that a step builds only the values that changed.
/// Every key is there at every reset and step with one type, and nothing in it is shared with
/// another info, so that a vector env can batch it: `action` is -1 and `action_label` "" after a
/// reset; `outcome` is "" and `ended` false while the trial runs.
class InfoMaker {
public:
  explicit InfoMaker(app::Environment& e) : env_(e) {
    const auto& m = e.model();
    for (const auto& session : m.plan.sessions) sessions_.emplace_back(session.name);
    for (std::uint32_t a = 0; a < (1U << m.arch.modules[e.module()].output_bits); ++a)
      actions_.emplace_back(m.action_reading(e.module(), a));
    for (const auto& g : m.world.robot.groups) groups_.emplace_back(g.name);
  }

  /// numpy.integer, the type a numpy action has.
  [[nodiscard]] const py::object& numpy_integer() const { return numpy_integer_; }
  [[nodiscard]] app::Environment& environment() const { return env_; }

  /// The module's condition as a fresh array of its bits: a copy of the array made when the
  /// state first occurred (one call, no dtype or shape to build).
  py::object observation(std::uint32_t state) {
    auto it = observations_.find(state);
    if (it == observations_.end())
      it = observations_.emplace(state, bits(state, env_.model().arch.condition_bits(env_.module()))).first;
    return py::reinterpret_steal<py::object>(
        py::detail::npy_api::get().PyArray_NewCopy_(it->second.ptr(), 0 /* C order */));
  }

  py::dict operator()(const app::Environment& e, std::int64_t action) {
    const ExternalLearner& l = e.learner();
    const std::int64_t ns = e.time().ns();
    py::dict d = presized(kKeys); // no growing as the keys go in
    set(d, k_.trial, py::int_(e.trial()));
    set(d, k_.session, sessions_[e.session()]);
    set(d, k_.cycle, py::int_(l.cycles()));
    set(d, k_.max_cycles, py::int_(l.session().max_cycles));
    set(d, k_.sim_time_s, py::float_(static_cast<double>(ns) / 1e9));
    set(d, k_.sim_time_ns, py::int_(ns));
    set(d, k_.cost, py::float_(l.last_cost()));
    set(d, k_.trial_cost, py::float_(l.trial_cost()));
    set(d, k_.state, py::int_(l.state()));
    set(d, k_.condition, condition(e, l.state()));
    set(d, k_.packet, packet(l.percept()));
    set(d, k_.stall_counter, py::int_(l.stall_counter()));
    set(d, k_.action, py::int_(action));
    set(d, k_.action_label, action < 0 ? k_.empty : actions_[static_cast<std::size_t>(action)]);
    const auto o = e.outcome();
    set(d, k_.ended, py::bool_(o.has_value()));
    set(d, k_.outcome, o ? py::str(std::string(to_string(*o))) : k_.empty);
    const auto c = e.estop();
    py::dict estop = presized(4);
    set(estop, k_.tripped, py::bool_(c.has_value()));
    set(estop, k_.object, c ? py::str(c->object) : k_.empty);
    set(estop, k_.x_m, c ? py::float_(c->point.x()) : k_.zero);
    set(estop, k_.y_m, c ? py::float_(c->point.y()) : k_.zero);
    set(d, k_.estop, estop);
    return d;
  }

private:
  static void set(py::dict& d, const py::str& key, const py::handle& value) {
    if (PyDict_SetItem(d.ptr(), key.ptr(), value.ptr()) != 0) throw py::error_already_set();
  }
  const py::str& condition(const app::Environment& e, std::uint32_t state) {
    auto it = conditions_.find(state);
    if (it == conditions_.end()) it = conditions_.emplace(state, e.model().condition_reading(e.module(), state)).first;
    return it->second;
  }
  /// The packet as a dict of group dicts, made afresh: each a presized dict.
  py::dict packet(const Percept& p) const {
    py::dict d = presized(p.group_count);
    for (std::size_t i = 0; i < p.group_count; ++i) {
      const GroupReading& g = p.groups[i];
      py::dict r = presized(4);
      set(r, k_.range, py::int_(g.range));
      set(r, k_.goal1, py::bool_(g.goal1));
      set(r, k_.goal2, py::bool_(g.goal2));
      set(r, k_.obstacle, py::bool_(g.obstacle));
      set(d, groups_[i], r);
    }
    return d;
  }
  static constexpr Py_ssize_t kKeys = 17; ///< an info's keys
  static py::dict presized(Py_ssize_t n) { return py::reinterpret_steal<py::dict>(_PyDict_NewPresized(n)); }

  struct Keys {
    py::str trial{"trial"}, session{"session"}, cycle{"cycle"}, max_cycles{"max_cycles"}, sim_time_s{"sim_time_s"},
        sim_time_ns{"sim_time_ns"}, cost{"cost"}, trial_cost{"trial_cost"}, state{"state"}, condition{"condition"},
        packet{"packet"}, stall_counter{"stall_counter"}, action{"action"}, action_label{"action_label"},
        ended{"ended"}, outcome{"outcome"}, estop{"estop"}, tripped{"tripped"}, object{"object"}, x_m{"x_m"},
        y_m{"y_m"}, range{"range"}, goal1{"goal1"}, goal2{"goal2"}, obstacle{"obstacle"}, empty{""};
    py::float_ zero{0.0};
  } k_;
  std::vector<py::str> sessions_, actions_, groups_;
  std::unordered_map<std::uint32_t, py::str> conditions_; ///< by state, as each first occurs
  py::object numpy_integer_ = py::module_::import("numpy").attr("integer");
  app::Environment& env_;
  std::unordered_map<std::uint32_t, py::object> observations_; ///< by state, never handed out
};

/// Env.step in one call: the action checked (an integer of Discrete(n); a bool is an integer, as
/// Gymnasium's Discrete takes it), the world run to the next decision, and (observation, reward,
/// terminated, truncated, info).
py::tuple env_step(InfoMaker& info, const py::handle& action) {
  app::Environment& e = info.environment();
  const std::uint32_t n = 1U << e.model().arch.modules[e.module()].output_bits;
  std::int64_t a = -1;
  if (PyLong_Check(action.ptr()) || py::isinstance(action, info.numpy_integer()))
    a = action.cast<std::int64_t>();
  else
    throw py::value_error(fmt::format("action {} is not in Discrete({}): give an integer from 0 to {}",
                                      py::repr(action).cast<std::string>(), n, n - 1));
  if (a < 0 || a >= static_cast<std::int64_t>(n))
    throw py::value_error(fmt::format("action {} is not in Discrete({}): give an integer from 0 to {}", a, n, n - 1));
  if (!e.begun()) throw std::logic_error("step before reset: call reset() to begin an episode");
  if (e.ended()) throw std::logic_error("step after the episode ended (terminated or truncated): call reset()");
  e.step(static_cast<std::uint32_t>(a));
  const auto o = e.outcome();
  const bool terminated = o && (*o == Outcome::goal || *o == Outcome::estop);
  const bool truncated = o && !terminated;
  return py::make_tuple(info.observation(e.learner().state()), -e.learner().last_cost(), terminated, truncated,
                        info(e, a));
}

/// The room as plain data, for pictures (render), never for a learner.
py::dict arena(const dsl::ScenarioModel& m) {
  py::dict d;
  py::list walls, circles, beacons;
  for (const auto& w : m.world.map.walls)
    walls.append(py::make_tuple(w.name, w.from.x(), w.from.y(), w.to.x(), w.to.y()));
  for (const auto& c : m.world.map.circles)
    circles.append(py::make_tuple(c.name, c.center.x(), c.center.y(), c.radius_m));
  for (const auto& b : m.world.map.beacons)
    beacons.append(py::make_tuple(b.name, b.position.x(), b.position.y(), b.radius_m, b.frequency));
  d["walls"] = walls;
  d["circles"] = circles;
  d["beacons"] = beacons;
  d["robot_radius_m"] = m.world.robot.radius_m;
  return d;
}

/// The scenario as a run takes it: `trials` (0: the plan's) and the seed.
dsl::ScenarioModel as_run(const Scenario& s, std::optional<std::uint64_t> seed, std::uint32_t trials) {
  dsl::ScenarioModel m = s.model;
  if (seed) m.set_seed(*seed);
  if (trials > 0) m.plan.resize(trials);
  return m;
}

/// One robot's trials as rows: (trial, session, start, cycles, outcome, sim_time_ns, cost).
using TrialRow = std::tuple<std::uint32_t, std::string, std::string, std::uint32_t, std::string, std::int64_t, double>;
TrialRow trial_row(const dsl::ScenarioModel& m, const TrialRecord& t, const std::vector<devices::StartPose>& starts) {
  const auto& start = starts[t.start_index];
  return {t.trial,
          m.plan.sessions[t.session].name,
          start.name.empty() ? std::to_string(t.start_index + 1) : start.name,
          t.result.cycles,
          std::string(to_string(t.result.outcome)),
          t.result.duration.ns(),
          t.result.cost};
}

} // namespace

app::EnvironmentSettings dqlcs::python::environment_settings(const std::string& module, std::optional<double> compute_s,
                                                             std::optional<std::uint64_t> seed) {
  app::EnvironmentSettings st;
  st.module = module;
  st.seed = seed;
  if (compute_s) {
    if (!(*compute_s >= 0.0 && *compute_s <= 60.0))
      throw py::value_error(fmt::format("compute_s = {} must lie in [0, 60] seconds", *compute_s));
    st.compute = SimTime::from_seconds(*compute_s);
  }
  return st;
}

namespace {

/// Ctrl-C while a run holds no GIL: asked between trials, it takes the GIL for Python's signal
/// handlers to run (a trial takes well under a second); once one raised (KeyboardInterrupt) the
/// run stops there, and the caller, the GIL back, raises it.
struct Interrupt {
  bool raised = false;
  bool operator()() {
    if (!raised) {
      py::gil_scoped_acquire gil;
      raised = PyErr_CheckSignals() != 0;
    }
    return raised;
  }
};

/// `dqlcs run` in-process: every robot's trials (robot "" alone), and with `out` the files
/// `dqlcs run --out` writes.
std::vector<std::pair<std::string, std::vector<TrialRow>>> run(const Scenario& s, std::optional<std::uint64_t> seed,
                                                               std::uint32_t trials, const std::string& out) {
  const dsl::ScenarioModel m = as_run(s, seed, trials);
  const app::Provenance how{
      fmt::format("dqlcs.run('{}', seed={}{})", m.file, m.seed, trials > 0 ? fmt::format(", trials={}", trials) : "")};
  std::vector<std::pair<std::string, std::vector<TrialRow>>> rows;
  std::vector<std::pair<std::string, std::string>> files;
  // The folder is checked and locked before the run, as `dqlcs run --out` locks it (one
  // implementation, app::OutputDir): a bad `out`, or one another run is writing, fails at once.
  std::optional<app::OutputDir> dir;
  if (!out.empty()) {
    std::string error;
    dir = app::OutputDir::open(out, error, app::OutputDir::Use::set, "out");
    if (!dir) throw py::value_error(error);
  }
  Interrupt interrupt;
  {
    py::gil_scoped_release free;
    if (m.robots.empty()) {
      app::RunSettings settings;
      settings.stop = std::ref(interrupt);
      const app::RunResult r = app::run_scenario(m, settings);
      auto& robot = rows.emplace_back(std::string{}, std::vector<TrialRow>{}).second;
      for (const auto& t : r.trials) robot.push_back(trial_row(m, t, m.world.starts));
      if (!out.empty() && !interrupt.raised) files = app::output_files(m, r, false, how);
    } else {
      app::GroupHooks hooks;
      hooks.stop = std::ref(interrupt);
      const app::GroupRun g = app::run_group(m, hooks);
      for (std::size_t i = 0; i < g.members.size(); ++i) {
        auto& robot = rows.emplace_back(g.members[i].name, std::vector<TrialRow>{}).second;
        for (const auto& t : g.members[i].trials) robot.push_back(trial_row(m, t.record, m.robots[i].starts));
      }
      if (!out.empty() && !interrupt.raised) files = app::group_output_files(m, g, how);
    }
  }
  if (interrupt.raised) throw py::error_already_set(); // KeyboardInterrupt; nothing written
  if (dir) dir->replace(files);
  return rows;
}

app::SweepSettings sweep_settings(unsigned jobs) {
  app::SweepSettings st;
  st.jobs = jobs;
  st.bootstrap = 0; // per-trial intervals are the files' (dqlcs sweep --out); none drawn here
  return st;
}

/// Each scenario's per-seed metrics: (name, column names, rows in seed order).
using SeedRows = std::tuple<std::string, std::vector<std::string>, std::vector<std::vector<double>>>;
std::vector<SeedRows> sweep(const std::vector<const Scenario*>& scenarios, const std::vector<std::uint64_t>& seeds,
                            std::uint32_t trials, unsigned jobs) {
  std::vector<dsl::ScenarioModel> models;
  for (const auto* s : scenarios) models.push_back(as_run(*s, std::nullopt, trials));
  std::vector<SeedRows> out;
  py::gil_scoped_release free;
  for (const auto& sw : app::sweep(models, seeds, sweep_settings(jobs))) {
    std::vector<std::vector<double>> rows;
    for (std::size_t r = 0; r < sw.per_seed.rows(); ++r) rows.push_back(sw.per_seed.row(r));
    out.emplace_back(sw.model.name, sw.columns.names, std::move(rows));
  }
  return out;
}

py::dict compare(const std::vector<const Scenario*>& scenarios, const std::vector<std::uint64_t>& seeds,
                 const std::string& metric, std::uint32_t trials, unsigned jobs, std::uint32_t resamples) {
  std::vector<dsl::ScenarioModel> models;
  for (const auto* s : scenarios) models.push_back(as_run(*s, std::nullopt, trials));
  app::SweepSettings st = sweep_settings(jobs);
  if (const std::uint32_t n = app::last_n_of(metric)) st.metrics.last = n;
  for (const auto& m : models) {
    if (app::metric_column(m, st.metrics, metric) < 0)
      throw py::value_error(
          fmt::format("unknown metric '{}' for scenario '{}'; use {}", metric, m.name, app::kMetricHelp));
    if (const std::string why = app::last_n_error(m, st.metrics.last); !why.empty() && app::last_n_of(metric) != 0)
      throw py::value_error(fmt::format("metric {}: {}", metric, why));
  }
  app::Comparison c;
  {
    py::gil_scoped_release free;
    c = app::compare(app::sweep(models, seeds, st), st, metric, resamples);
  }
  py::dict d;
  d["metric"] = c.metric;
  d["meaning"] = c.meaning;
  d["higher_is_better"] = c.higher_is_better;
  d["seeds"] = c.seeds;
  // By index, in the scenarios' order: dqlcs.compare keys them by label (two may share a name).
  py::list values;
  for (const auto& s : c.scenarios) values.append(py::array_t<double>(s.values.size(), s.values.data()));
  d["values"] = values;
  py::list pairs;
  for (const auto& p : c.pairs) {
    py::dict q;
    q["a"] = p.a;
    q["b"] = p.b;
    q["p"] = p.test.p;
    q["u"] = p.test.u;
    q["a12"] = p.test.a12;
    q["exact"] = p.test.exact;
    q["median_difference"] = p.median_difference;
    q["difference_ci"] = py::make_tuple(p.difference_ci.lo, p.difference_ci.hi);
    q["better"] = p.better_index ? py::object(py::int_(*p.better_index)) : py::object(py::none());
    pairs.append(q);
  }
  d["pairs"] = pairs;
  return d;
}

} // namespace

PYBIND11_MODULE(_dqlcs, mod) {
  mod.doc() = "dqlcs's compiled core: scenarios, the stepped timed world, random streams";
  mod.attr("__version__") = std::string(app::kVersion);
  py::register_exception<ScenarioError>(mod, "ScenarioError", PyExc_ValueError);
  mod.attr("MAX_SEED") = app::kMaxSeed;
  mod.def("run", &run, py::arg("scenario"), py::arg("seed") = std::nullopt, py::arg("trials") = 0,
          py::arg("out") = std::string{}, "dqlcs run in-process: each robot's trial rows");
  mod.def("sweep", &sweep, py::arg("scenarios"), py::arg("seeds"), py::arg("trials") = 0, py::arg("jobs") = 1,
          "dqlcs sweep in-process: each scenario's per-seed metrics");
  mod.def("compare", &compare, py::arg("scenarios"), py::arg("seeds"), py::arg("metric"), py::arg("trials") = 0,
          py::arg("jobs") = 1, py::arg("resamples") = 2000, "dqlcs compare in-process");
  mod.def(
      "find_shipped",
      [](const std::string& name, const std::vector<std::string>& roots, bool experiment) {
        std::string error;
        auto found = dsl::find_shipped(name, roots, experiment ? dsl::kExperimentFolders : dsl::kScenarioFolders,
                                       experiment ? "experiment" : "scenario", error);
        if (!found) throw py::value_error(error);
        return *found;
      },
      py::arg("name"), py::arg("roots"), py::arg("experiment") = false,
      "the shipped scenario (or experiment) of that name under the roots, as `dqlcs run NAME` finds it");
  mod.def("is_shipped_name", &dsl::is_shipped_name, py::arg("arg"));
  mod.def(
      "parse_seeds",
      [](const std::string& text, const std::string& what) {
        std::string error;
        auto seeds = app::parse_seeds(text, error, what);
        if (!error.empty()) throw py::value_error(error);
        return seeds;
      },
      py::arg("text"), py::arg("what") = "seeds", "seeds as `--seeds` reads them: ranges and lists, none twice");

  py::class_<Scenario>(mod, "Scenario", "A compiled scenario (load_scenario)")
      .def_property_readonly("name", [](const Scenario& s) { return s.model.name; })
      .def_property_readonly("file", [](const Scenario& s) { return s.model.file; })
      .def_property_readonly("seed", [](const Scenario& s) { return s.model.seed; })
      .def_property_readonly("trials", [](const Scenario& s) { return s.model.plan.trials(); })
      .def_property_readonly("robots", [](const Scenario& s) { return s.model.robots.size(); })
      .def_property_readonly(
          "map", [](const Scenario& s) { return arena(s.model); },
          "the room, for pictures: walls, circles, beacons and the robot's radius (metres)")
      .def_property_readonly("modules", [](const Scenario& s) {
        std::vector<std::string> names;
        for (const auto& md : s.model.arch.modules) names.push_back(md.name);
        return names;
      });
  mod.def("load_scenario", &load, py::arg("path"),
          py::arg("overrides") = std::vector<std::pair<std::string, std::string>>{},
          "Loads and compiles a scenario file; raises ScenarioError (a ValueError) with every located message");

  py::class_<RngStream>(mod, "Stream", "A named random stream: dqlcs's own engine and distributions")
      .def(py::init<std::uint64_t, std::string_view>(), py::arg("seed"), py::arg("name"))
      .def("next_u64", &RngStream::next_u64)
      .def(
          "below",
          [](RngStream& r, std::uint64_t n) {
            if (n == 0) throw py::value_error("Stream.below(0): n must be at least 1 (a draw from [0, n))");
            return r.below(n);
          },
          py::arg("n"), "uniform integer in [0, n), n >= 1")
      .def("uniform01", &RngStream::uniform01, "uniform real in [0, 1), 53 random bits")
      .def(
          "bernoulli",
          [](RngStream& r, double p) {
            if (!(p >= 0.0 && p <= 1.0))
              throw py::value_error(fmt::format("Stream.bernoulli({}): p must be a probability in [0, 1]", p));
            return r.bernoulli(p);
          },
          py::arg("p"), "True with probability p in [0, 1]; always one draw")
      .def(
          "normal",
          [](RngStream& r, double mean, double sd) {
            if (!std::isfinite(mean) || !std::isfinite(sd) || sd < 0.0)
              throw py::value_error(fmt::format(
                  "Stream.normal({}, {}): the mean must be finite and the standard deviation finite and >= 0", mean,
                  sd));
            return r.normal(mean, sd);
          },
          py::arg("mean"), py::arg("sd"), "normal with mean and standard deviation sd >= 0");

  python::bind_vector(mod);
  python::bind_measure(mod);

  py::class_<InfoMaker>(mod, "InfoMaker", "An Environment's steps and info dicts, made fast (dqlcs.Env keeps one)")
      .def(py::init<app::Environment&>(), py::arg("environment"), py::keep_alive<1, 2>())
      .def("step", &env_step, py::arg("action"),
           "step and (observation, reward, terminated, truncated, info), in one call")
      .def(
          "reset",
          [](InfoMaker& m, std::optional<std::uint64_t> seed) {
            app::Environment& e = m.environment();
            e.reset(seed);
            return py::make_tuple(m.observation(e.learner().state()), m(e, -1));
          },
          py::arg("seed") = std::nullopt, "reset and (observation, info), in one call");

  py::class_<app::Environment>(mod, "Environment", "A scenario stepped by an outside learner (dqlcs.Env wraps it)")
      .def(py::init([](const Scenario& s, const std::string& module, std::optional<double> compute_s,
                       std::optional<std::uint64_t> seed) {
             const app::EnvironmentSettings st = python::environment_settings(module, compute_s, seed);
             try {
               return app::Environment(s.model, st);
             } catch (const std::invalid_argument& e) {
               throw py::value_error(e.what());
             }
           }),
           py::arg("scenario"), py::arg("module") = "", py::arg("compute_s") = std::nullopt,
           py::arg("seed") = std::nullopt)
      .def("reset", &app::Environment::reset, py::arg("seed") = std::nullopt)
      .def(
          "step",
          [](app::Environment& e, std::int64_t action) {
            const std::uint32_t n = 1U << e.model().arch.modules[e.module()].output_bits;
            if (action < 0 || action >= static_cast<std::int64_t>(n))
              throw py::value_error(fmt::format("action {} is outside Discrete({})", action, n));
            if (!e.begun()) throw std::logic_error("step before reset: call reset() to begin an episode");
            if (e.ended()) throw std::logic_error("step after the episode ended: call reset() to begin the next");
            e.step(static_cast<std::uint32_t>(action));
          },
          py::arg("action"))

      .def_property_readonly("begun", &app::Environment::begun)
      .def_property_readonly("ended", &app::Environment::ended)
      .def_property_readonly("outcome",
                             [](const app::Environment& e) -> std::optional<std::string> {
                               if (const auto o = e.outcome()) return std::string(to_string(*o));
                               return std::nullopt;
                             })
      .def_property_readonly("trial", &app::Environment::trial)
      .def_property_readonly("session", &app::Environment::session)
      .def_property_readonly("session_name",
                             [](const app::Environment& e) { return e.model().plan.sessions[e.session()].name; })
      .def_property_readonly("seed", &app::Environment::seed)
      .def_property_readonly("module_name",
                             [](const app::Environment& e) { return e.model().arch.modules[e.module()].name; })
      .def_property_readonly("condition_bits",
                             [](const app::Environment& e) { return e.model().arch.condition_bits(e.module()); })
      .def_property_readonly(
          "action_count",
          [](const app::Environment& e) { return 1U << e.model().arch.modules[e.module()].output_bits; })
      .def("action_label",
           [](const app::Environment& e, std::uint32_t a) { return e.model().action_reading(e.module(), a); })
      .def("condition_label",
           [](const app::Environment& e, std::int64_t s) {
             return e.model().condition_reading(e.module(), checked_state(e.model(), e.module(), s));
           })
      .def_property_readonly("state", [](const app::Environment& e) { return e.learner().state(); })
      .def_property_readonly("observation",
                             [](const app::Environment& e) {
                               return bits(e.learner().state(), e.model().arch.condition_bits(e.module()));
                             })
      .def_property_readonly("packet",
                             [](const app::Environment& e) { return packet(e.model(), e.learner().percept()); })
      .def_property_readonly("cost", [](const app::Environment& e) { return e.learner().last_cost(); })
      .def_property_readonly("trial_cost", [](const app::Environment& e) { return e.learner().trial_cost(); })
      .def_property_readonly("at_goal", [](const app::Environment& e) { return e.learner().at_goal(); })
      .def_property_readonly("cycles", [](const app::Environment& e) { return e.learner().cycles(); })
      .def_property_readonly("max_cycles", [](const app::Environment& e) { return e.learner().session().max_cycles; })
      .def_property_readonly("stall_counter", [](const app::Environment& e) { return e.learner().stall_counter(); })
      .def_property_readonly("sim_time_ns", [](const app::Environment& e) { return e.time().ns(); })
      .def_property_readonly("pose",
                             [](const app::Environment& e) {
                               const devices::Pose p = e.pose();
                               return py::make_tuple(p.position.x(), p.position.y(), p.heading_rad);
                             })
      .def_property_readonly("estop", [](const app::Environment& e) { return estop_record(e.estop()); })
      .def("stream", &app::Environment::stream, py::arg("name"),
           "a fresh stream seeded as the built-in one of that name (\"learner.<module>\", \"mediator\")");

  using app::GroupEnvironment;
  const auto robot = [](const GroupEnvironment& e, std::size_t i) -> const ExternalLearner& {
    if (i >= e.size() || !e.played(i)) throw py::index_error(fmt::format("robot {} is not played from outside", i));
    return e.learner(i);
  };
  py::class_<GroupEnvironment>(mod, "GroupEnvironment",
                               "A group of robots stepped by outside learners (dqlcs.GroupEnv)")
      .def(py::init(
               [](const Scenario& s, std::vector<std::string> robots, std::optional<std::uint64_t> seed, bool rounds) {
                 try {
                   return GroupEnvironment(s.model, std::move(robots), seed,
                                           rounds ? devices::AwaitMode::round : devices::AwaitMode::each);
                 } catch (const std::invalid_argument& e) {
                   throw py::value_error(e.what());
                 }
               }),
           py::arg("scenario"), py::arg("robots") = std::vector<std::string>{}, py::arg("seed") = std::nullopt,
           py::arg("rounds") = false)
      .def("reset", &GroupEnvironment::reset, py::arg("seed") = std::nullopt)
      .def("step", &GroupEnvironment::step, py::arg("member"), py::arg("action"))
      .def_property_readonly("begun", &GroupEnvironment::begun)
      .def_property_readonly("ended", &GroupEnvironment::ended)
      .def_property_readonly("awaiting", [](const GroupEnvironment& e) { return e.awaiting(); })
      .def_property_readonly("trial", &GroupEnvironment::trial)
      .def_property_readonly("seed", &GroupEnvironment::seed)
      .def_property_readonly("sim_time_ns", [](const GroupEnvironment& e) { return e.time().ns(); })
      .def_property_readonly("robot_names",
                             [](const GroupEnvironment& e) {
                               std::vector<std::string> names;
                               for (const auto& r : e.model().robots) names.push_back(r.name);
                               return names;
                             })
      .def_property_readonly("module_name",
                             [](const GroupEnvironment& e) { return e.model().arch.modules[e.module()].name; })
      .def_property_readonly("condition_bits",
                             [](const GroupEnvironment& e) { return e.model().arch.condition_bits(e.module()); })
      .def_property_readonly(
          "action_count",
          [](const GroupEnvironment& e) { return 1U << e.model().arch.modules[e.module()].output_bits; })
      .def("action_label",
           [](const GroupEnvironment& e, std::uint32_t a) { return e.model().action_reading(e.module(), a); })
      .def("condition_label",
           [](const GroupEnvironment& e, std::int64_t s) {
             return e.model().condition_reading(e.module(), checked_state(e.model(), e.module(), s));
           })
      .def("played", &GroupEnvironment::played)
      .def("awaits", py::overload_cast<std::size_t>(&GroupEnvironment::awaiting, py::const_), py::arg("member"))
      .def("asked_at_ns", [](const GroupEnvironment& e, std::size_t i) { return e.asked_at(i).ns(); })
      .def("running", &GroupEnvironment::running)
      .def("outcome",
           [](const GroupEnvironment& e, std::size_t i) -> std::optional<std::string> {
             if (const auto r = e.result(i)) return std::string(to_string(r->outcome));
             return std::nullopt;
           })
      .def("ended_at_ns",
           [](const GroupEnvironment& e, std::size_t i) -> std::optional<std::int64_t> {
             if (const auto r = e.result(i)) return r->duration.ns();
             return std::nullopt;
           })
      .def("state", [robot](const GroupEnvironment& e, std::size_t i) { return robot(e, i).state(); })
      .def("observation",
           [robot](const GroupEnvironment& e, std::size_t i) {
             return bits(robot(e, i).state(), e.model().arch.condition_bits(e.module()));
           })
      .def("packet",
           [robot](const GroupEnvironment& e, std::size_t i) { return packet(e.model(), robot(e, i).percept()); })
      .def("cost", [robot](const GroupEnvironment& e, std::size_t i) { return robot(e, i).last_cost(); })
      .def("trial_cost", [robot](const GroupEnvironment& e, std::size_t i) { return robot(e, i).trial_cost(); })
      .def("cycles", [robot](const GroupEnvironment& e, std::size_t i) { return robot(e, i).cycles(); })
      .def("pose",
           [](const GroupEnvironment& e, std::size_t i) {
             const devices::Pose p = e.pose(i);
             return py::make_tuple(p.position.x(), p.position.y(), p.heading_rad);
           })
      .def("stream", &GroupEnvironment::stream, py::arg("member"), py::arg("name"));
}
