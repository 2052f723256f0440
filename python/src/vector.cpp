// dqlcs._dqlcs.VectorEnvironment (#51): many worlds of one scenario stepped in native code on a
// pool of threads with the GIL released, their observations, rewards, terminations, truncations
// and infos handed to Python as numpy arrays, Gymnasium's vector convention: a dict of arrays, each
// key with a `_key` mask of the sub-environments it applies to. dqlcs.VectorEnv wraps it.
#include "bindings.hpp"

#include "dqlcs/app/running/vector_environment.hpp"

#include <fmt/format.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <array>
#include <cstring>
#include <optional>
#include <string>
#include <vector>

namespace py = pybind11;
using namespace dqlcs;

namespace {

constexpr std::size_t kOutcomeWidth = 12; ///< characters of the outcome dtype: "link_failure", the longest

/// A new array of `n` (by `cols`) elements of a dtype looked up once: one call of numpy's C API.
py::object new_array(const py::handle& descr, std::size_t n, std::size_t cols = 0) {
  const auto& api = py::detail::npy_api::get();
  const Py_intptr_t dims[2] = {static_cast<Py_intptr_t>(n), static_cast<Py_intptr_t>(cols)};
  descr.inc_ref(); // the call takes a reference
  PyObject* a =
      api.PyArray_NewFromDescr_(api.PyArray_Type_, descr.ptr(), cols ? 2 : 1, dims, nullptr, nullptr, 0, nullptr);
  if (a == nullptr) throw py::error_already_set();
  return py::reinterpret_steal<py::object>(a);
}
template <class T>
T* data_of(const py::object& a) {
  return reinterpret_cast<T*>(reinterpret_cast<py::detail::PyArray_Proxy*>(a.ptr())->data);
}
void set(py::dict& d, const py::str& key, const py::handle& value) {
  if (PyDict_SetItem(d.ptr(), key.ptr(), value.ptr()) != 0) throw py::error_already_set();
}
/// `text` (ASCII, or code points already) into a numpy unicode slot of `width` characters, zero-padded.
template <class Text>
void write_text(char32_t* out, std::size_t width, const Text& text) {
  std::fill(out, out + width, U'\0');
  for (std::size_t k = 0; k < text.size() && k < width; ++k)
    out[k] = static_cast<char32_t>(static_cast<std::make_unsigned_t<typename Text::value_type>>(text[k]));
}
/// A UTF-8 name as its code points (what a numpy unicode array holds), by Python's decoder.
std::u32string code_points(const std::string& utf8) {
  const py::str s(utf8);
  std::u32string out(static_cast<std::size_t>(PyUnicode_GetLength(s.ptr())), U'\0');
  for (Py_ssize_t k = 0; k < static_cast<Py_ssize_t>(out.size()); ++k)
    out[static_cast<std::size_t>(k)] = static_cast<char32_t>(PyUnicode_ReadChar(s.ptr(), k));
  return out;
}
/// A state's bits, the first input's leftmost, into `bits` int8 slots.
void write_bits(std::int8_t* out, std::uint32_t state, std::uint32_t bits) {
  for (std::uint32_t b = 0; b < bits; ++b) out[b] = static_cast<std::int8_t>((state >> (bits - 1 - b)) & 1U);
}

/// What the vector binding hands out, made fast: every output array allocated by one call of
/// numpy's C API from dtypes looked up once, before the step, and filled by the thread that
/// stepped each sub-environment as soon as it is done, without the GIL (nothing in them is a Python
/// object); the dict keys are Python strings made once.
class VectorEnv {
public:
  VectorEnv(const dsl::ScenarioModel& m, std::size_t n, const app::EnvironmentSettings& settings, unsigned threads,
            app::Autoreset mode)
      : v_(m, n, settings, threads, mode), bits_(m.arch.condition_bits(v_.env(0).module())),
        actions_(1U << m.arch.modules[v_.env(0).module()].output_bits) {
    const auto& api = py::detail::npy_api::get();
    for (const auto& [type, slot] :
         {std::pair{py::detail::npy_api::NPY_INT8_, &int8_}, std::pair{py::detail::npy_api::NPY_INT64_, &int64_},
          std::pair{py::detail::npy_api::NPY_DOUBLE_, &double_}, std::pair{py::detail::npy_api::NPY_BOOL_, &bool_},
          std::pair{py::detail::npy_api::NPY_OBJECT_, &object_}})
      *slot = py::reinterpret_steal<py::object>(api.PyArray_DescrFromType_(type));
    for (const auto& s : m.plan.sessions) {
      session_names_.push_back(code_points(s.name));
      session_width_ = std::max(session_width_, session_names_.back().size());
    }
    outcome_ = py::dtype(fmt::format("<U{}", kOutcomeWidth));
    session_ = py::dtype(fmt::format("<U{}", session_width_));
    for (const py::str* key : info_keys()) masks_.emplace_back("_" + key->cast<std::string>());
  }

  [[nodiscard]] std::size_t size() const { return v_.size(); }
  [[nodiscard]] std::uint32_t bits() const { return bits_; }
  [[nodiscard]] std::uint32_t actions() const { return actions_; }
  [[nodiscard]] const app::VectorEnvironment& inner() const { return v_; }

  py::tuple reset(const std::vector<std::optional<std::uint64_t>>& seeds) {
    Outputs out(*this, false);
    {
      const py::gil_scoped_release free;
      v_.reset(seeds, [&](std::size_t i) { out.fill(i, v_.last(i)); });
    }
    return py::make_tuple(out.obs, infos(out));
  }

  py::tuple step(const py::array_t<std::int64_t, py::array::c_style | py::array::forcecast>& actions) {
    if (actions.ndim() != 1 || static_cast<std::size_t>(actions.shape(0)) != v_.size())
      throw py::value_error(fmt::format("step takes {} actions, one a sub-environment, as an array of shape ({},), "
                                        "not shape {}",
                                        v_.size(), v_.size(), shape_text(actions)));
    const std::int64_t* a = actions.data();
    for (std::size_t i = 0; i < v_.size(); ++i)
      if (a[i] < 0 || a[i] >= static_cast<std::int64_t>(actions_))
        throw py::value_error(fmt::format("action {} of sub-environment {} is not in Discrete({}): give an integer "
                                          "from 0 to {}",
                                          a[i], i, actions_, actions_ - 1));
    // Every output array is made here, with the GIL; the thread that steps a sub-environment
    // fills its slots of them as soon as it is done, without it.
    Outputs out(*this, true);
    {
      const py::gil_scoped_release free;
      v_.step(a, [&](std::size_t i) { out.fill(i, v_.last(i)); });
    }
    py::dict info = infos(out);
    if (v_.mode() == app::Autoreset::same_step) final_infos(info);
    return py::make_tuple(out.obs, out.rewards, out.terminated, out.truncated, info);
  }

private:
  /// One reset's or step's arrays, and where each sub-environment's values go in them.
  struct Outputs {
    /// Every array made, with the GIL.
    Outputs(const VectorEnv& v, bool stepped)
        : owner(v), n(v.v_.size()), obs(new_array(v.int8_, n, v.bits_)), trial(new_array(v.int64_, n)),
          session(new_array(v.session_, n)), cycle(new_array(v.int64_, n)), ns(new_array(v.int64_, n)),
          cost(new_array(v.double_, n)), trial_cost(new_array(v.double_, n)), state(new_array(v.int64_, n)),
          action(new_array(v.int64_, n)), ended(new_array(v.bool_, n)), outcome(new_array(v.outcome_, n)),
          mask(new_array(v.bool_, n)) {
      if (stepped) {
        rewards = new_array(v.double_, n);
        terminated = new_array(v.bool_, n);
        truncated = new_array(v.bool_, n);
      }
      std::fill(data_of<bool>(mask), data_of<bool>(mask) + n, true); // every key applies to every sub-environment
    }
    /// Sub-environment i's record into its slots: no Python object is touched (no GIL needed).
    void fill(std::size_t i, const app::SubStep& r) const {
      write_bits(data_of<std::int8_t>(obs) + i * owner.bits_, r.state, owner.bits_);
      data_of<std::int64_t>(trial)[i] = r.trial;
      write_text(data_of<char32_t>(session) + i * owner.session_width_, owner.session_width_,
                 owner.session_names_[r.session]);
      data_of<std::int64_t>(cycle)[i] = r.cycles;
      data_of<std::int64_t>(ns)[i] = r.sim_time_ns;
      data_of<double>(cost)[i] = r.cost;
      data_of<double>(trial_cost)[i] = r.trial_cost;
      data_of<std::int64_t>(state)[i] = r.state;
      data_of<std::int64_t>(action)[i] = r.action;
      data_of<bool>(ended)[i] = r.outcome.has_value();
      write_text(data_of<char32_t>(outcome) + i * kOutcomeWidth, kOutcomeWidth,
                 r.outcome ? std::string_view(to_string(*r.outcome)) : std::string_view());
      if (rewards) {
        data_of<double>(rewards)[i] = r.reward;
        data_of<bool>(terminated)[i] = r.terminated;
        data_of<bool>(truncated)[i] = r.truncated;
      }
    }

    const VectorEnv& owner;
    std::size_t n;
    py::object obs, trial, session, cycle, ns, cost, trial_cost, state, action, ended, outcome, mask;
    py::object rewards, terminated, truncated; ///< a step's only
  };

  /// The info keys, in the dict's order; masks_ holds "_key" for each, in the same order.
  std::array<const py::str*, 10> info_keys() const {
    return {&k_.trial,      &k_.session, &k_.cycle,  &k_.sim_time_ns, &k_.cost,
            &k_.trial_cost, &k_.state,   &k_.action, &k_.ended,       &k_.outcome};
  }
  /// Gymnasium's vector convention: each key's array beside its mask (the one all-true mask).
  py::dict infos(const Outputs& out) const {
    const std::array<const py::object*, 10> values = {&out.trial, &out.session,    &out.cycle, &out.ns,
                                                      &out.cost,  &out.trial_cost, &out.state, &out.action,
                                                      &out.ended, &out.outcome};
    py::dict d = py::reinterpret_steal<py::dict>(_PyDict_NewPresized(2 * 10));
    const auto keys = info_keys();
    for (std::size_t k = 0; k < keys.size(); ++k) {
      set(d, *keys[k], *values[k]);
      set(d, masks_[k], out.mask);
    }
    return d;
  }

  /// same_step: the ended episodes' final observations and infos, masked to the sub-environments
  /// whose episode ended in this step (Gymnasium's final_obs and final_info).
  void final_infos(py::dict& d) const {
    const std::size_t n = v_.size();
    py::object has = new_array(bool_, n), obs = new_array(object_, n), reward = new_array(double_, n),
               terminated = new_array(bool_, n), truncated = new_array(bool_, n);
    auto** o = data_of<PyObject*>(obs); // numpy made it of NULLs: each slot takes a reference
    for (std::size_t i = 0; i < n; ++i) {
      const app::SubStep& s = v_.last(i);
      data_of<bool>(has)[i] = s.has_final;
      data_of<double>(reward)[i] = s.reward;
      data_of<bool>(terminated)[i] = s.terminated;
      data_of<bool>(truncated)[i] = s.truncated;
      if (!s.has_final) {
        Py_INCREF(Py_None);
        o[i] = Py_None;
        continue;
      }
      py::object one = new_array(int8_, bits_); // the final observation, as a single env's
      write_bits(data_of<std::int8_t>(one), s.final_state, bits_);
      o[i] = one.release().ptr();
    }
    set(d, k_.final_obs, obs);
    set(d, k_.final_obs_mask, has);
    py::dict fin;
    for (const auto& [key, value] : {std::pair{&k_.reward, &reward}, std::pair{&k_.terminated, &terminated},
                                     std::pair{&k_.truncated, &truncated}}) {
      set(fin, *key, *value);
      set(fin, py::str("_" + key->cast<std::string>()), has);
    }
    set(d, k_.final_info, fin);
    set(d, k_.final_info_mask, has);
  }

  static std::string shape_text(const py::array& a) {
    std::string s = "(";
    for (py::ssize_t k = 0; k < a.ndim(); ++k) s += fmt::format("{}{}", k ? ", " : "", a.shape(k));
    return s + (a.ndim() == 1 ? ",)" : ")");
  }

  app::VectorEnvironment v_;
  std::uint32_t bits_, actions_;
  py::object int8_, int64_, double_, bool_, object_;
  py::dtype outcome_, session_;
  std::vector<std::u32string> session_names_; ///< as code points
  std::size_t session_width_ = 1;             ///< characters of the session dtype: the longest name
  struct Keys {
    py::str trial{"trial"}, session{"session"}, cycle{"cycle"}, sim_time_ns{"sim_time_ns"}, cost{"cost"},
        trial_cost{"trial_cost"}, state{"state"}, action{"action"}, ended{"ended"}, outcome{"outcome"},
        final_obs{"final_obs"}, final_obs_mask{"_final_obs"}, final_info{"final_info"}, final_info_mask{"_final_info"},
        reward{"reward"}, terminated{"terminated"}, truncated{"truncated"};
  } k_;
  std::vector<py::str> masks_; ///< "_key" of each info key, in info_keys() order
};

} // namespace

namespace dqlcs::python {

void bind_vector(py::module_& mod) {
  py::class_<VectorEnv>(mod, "VectorEnvironment",
                        "Many worlds of one scenario stepped together in native code (dqlcs.VectorEnv wraps it)")
      .def(py::init([](const python::Scenario& s, std::size_t n, const std::string& module,
                       std::optional<double> compute_s, std::optional<std::uint64_t> seed, unsigned threads,
                       const std::string& mode) {
             const app::EnvironmentSettings st = python::environment_settings(module, compute_s, seed);
             if (mode != "next_step" && mode != "same_step")
               throw py::value_error(
                   fmt::format("autoreset mode '{}' is not one of next_step, same_step (Gymnasium's)", mode));
             try {
               return std::make_unique<VectorEnv>(s.model, n, st, threads,
                                                  mode == "next_step" ? app::Autoreset::next_step
                                                                      : app::Autoreset::same_step);
             } catch (const std::invalid_argument& e) {
               throw py::value_error(e.what());
             }
           }),
           py::arg("scenario"), py::arg("num_envs"), py::arg("module") = "", py::arg("compute_s") = std::nullopt,
           py::arg("seed") = std::nullopt, py::arg("threads") = 1, py::arg("autoreset_mode") = "next_step")
      .def("reset", &VectorEnv::reset, py::arg("seeds"))
      .def("step", &VectorEnv::step, py::arg("actions"))
      .def_property_readonly("num_envs", &VectorEnv::size)
      .def_property_readonly("condition_bits", &VectorEnv::bits)
      .def_property_readonly("action_count", &VectorEnv::actions)
      .def_property_readonly("threads", [](const VectorEnv& v) { return v.inner().threads(); })
      .def("seed", [](const VectorEnv& v, std::size_t i) { return v.inner().env(i).seed(); })
      .def("pose",
           [](const VectorEnv& v, std::size_t i) {
             if (i >= v.size()) throw py::index_error(fmt::format("no sub-environment {}", i));
             const devices::Pose p = v.inner().env(i).pose();
             return py::make_tuple(p.position.x(), p.position.y(), p.heading_rad);
           })
      .def("action_label", [](const VectorEnv& v, std::uint32_t a) {
        const auto& e = v.inner().env(0);
        return e.model().action_reading(e.module(), a);
      });
}

} // namespace dqlcs::python
