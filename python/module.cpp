// The claydem Python module (pybind11): load or build a scenario, run it whole or stage by
// stage, read the particle and contact arrays as numpy arrays, drive a loading loop from
// Python. docs/python.md is the guide; examples/ uses it; tests/python/ tests it. One file
// per part it binds (bindings.h lists them): the scenario and its cover, the runs, the
// flow model, the Model.
//
// Arrays: Model.particles() returns numpy views of the live particle arrays (no copy): they
// stay valid for the Model's lifetime (the store keeps its storage when it is reordered for
// locality), and writing into them changes the model (e.g. velocities). The order of the
// rows may change after a step (reordering by cell): `id` gives each row's identity.
// Contacts, events and walls are returned as copies (their arrays are rebuilt as contacts
// come and go).
#include <cstdlib>

#include "bindings.h"
#include "claydem/contact/pair_kernel.h"
#include "claydem/core/version.h"
#include "claydem/run/run_types.h"
#include "claydem/scenario/input_error.h"

namespace py = pybind11;

PYBIND11_MODULE(claydem, m) {
  using namespace claydem;
  m.doc() = "claydem: discrete element engine and virtual laboratory for cohesive soils";
  m.attr("__version__") = core::kVersion;

  py::register_exception<scenario::InputError>(m, "InputError", PyExc_ValueError);
  py::register_exception<run::RunError>(m, "RunError", PyExc_RuntimeError);
  python::bind_scenario(m);
  python::bind_runs(m);
  python::bind_flow(m);
  python::bind_model(m);
  if (const char* v = std::getenv("CLAYDEM_VECTOR_PATH"); v && !contact::set_vector_path(v))
    throw scenario::InputError(std::string("CLAYDEM_VECTOR_PATH = \"") + v + "\": allowed " +
                               std::string(contact::kVectorPathNames));
}
