// The claydem Python module's shared pieces (python/module.cpp lists the parts): numpy
// views and copies of the engine's arrays, JSON and override conversions, and each part's
// binding function.
#pragma once
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "claydem/scenario/input_error.h"

namespace claydem::python {

namespace py = pybind11;

// A numpy view of `v` that keeps `owner` alive.
template <class T>
inline py::array_t<T> view(std::vector<T>& v, py::handle owner) {
  return py::array_t<T>({static_cast<py::ssize_t>(v.size())}, {static_cast<py::ssize_t>(sizeof(T))},
                        v.data(), owner);
}
template <class T>
inline py::array_t<T> copy(const std::vector<T>& v) {
  py::array_t<T> a(static_cast<py::ssize_t>(v.size()));
  std::copy(v.begin(), v.end(), a.mutable_data());
  return a;
}

inline py::object json_to_py(const nlohmann::json& j) {
  return py::module_::import("json").attr("loads")(j.dump());
}

// A Python value as TOML text, for an override: bool, int, float, str, or a list of those.
inline std::string toml_text(const py::handle& v) {
  if (py::isinstance<py::bool_>(v)) return v.cast<bool>() ? "true" : "false";
  if (py::isinstance<py::int_>(v)) return py::str(v).cast<std::string>();
  if (py::isinstance<py::float_>(v)) {
    const double d = v.cast<double>();
    if (std::isnan(d)) return "nan";
    if (std::isinf(d)) return d > 0 ? "inf" : "-inf";
    std::string r = py::repr(v).cast<std::string>();  // the shortest text that reads back
    if (r.find_first_of(".eE") == std::string::npos) r += ".0";
    return r;
  }
  if (py::isinstance<py::str>(v)) return nlohmann::json(v.cast<std::string>()).dump();
  if (py::isinstance<py::list>(v) || py::isinstance<py::tuple>(v)) {
    std::string out = "[";
    bool first = true;
    for (const auto& e : v) {
      out += (first ? "" : ", ") + toml_text(e);
      first = false;
    }
    return out + "]";
  }
  throw scenario::InputError("override value " + py::repr(v).cast<std::string>() +
                             ": give a bool, int, float, str or a list of those");
}

// `overrides`: None, a dict {"simulation.timestep_safety": 0.3, ...} or a list of
// "KEY=VALUE" strings (TOML values), as the command line's --set.
inline std::vector<std::string> override_list(const py::object& overrides) {
  std::vector<std::string> out;
  if (overrides.is_none()) return out;
  if (py::isinstance<py::dict>(overrides)) {
    for (const auto& [k, v] : overrides.cast<py::dict>())
      out.push_back(py::str(k).cast<std::string>() + "=" + toml_text(v));
    return out;
  }
  for (const auto& e : overrides) out.push_back(py::str(e).cast<std::string>());
  return out;
}

// The parts of the module, one file each.
void bind_scenario(py::module_& m);  // scenario_bindings.cpp: Scenario, Cover, build_cover
void bind_runs(py::module_& m);      // run_bindings.cpp: reading, running, studies, CSV
void bind_flow(py::module_& m);      // flow_bindings.cpp: the barrier flow model
void bind_model(py::module_& m);     // model_bindings.cpp: Model, its stages and arrays

}  // namespace claydem::python
