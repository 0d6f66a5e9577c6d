// The claydem Python module: reading and running scenarios, lab series, studies; results CSVs.
#include "bindings.h"

#include <omp.h>

#include "claydem/contact/pair_kernel.h"
#include "claydem/field/scenario_run.h"
#include "claydem/io/scenario_reader.h"
#include "claydem/io/study_reader.h"
#include "claydem/io/table.h"
#include "claydem/run/run_types.h"

namespace claydem::python {

namespace {

scenario::Scenario load(const std::string& path, std::optional<uint64_t> seed,
                        const py::object& overrides) {
  return io::read_scenario_file(path, seed, override_list(overrides));
}

// A results CSV as {column: numpy array} (a column of words: a list of str).
py::dict read_csv(const std::string& path) {
  const io::Table t = io::read_csv(path);
  py::dict out;
  for (size_t k = 0; k < t.names.size(); ++k) {
    if (t.numeric[k])
      out[py::str(t.names[k])] = copy(t.cols[k]);
    else
      out[py::str(t.names[k])] = py::cast(t.text[k]);
  }
  return out;
}

}  // namespace

// Reading and running scenarios, lab series and their results.
void bind_runs(py::module_& m) {
  m.def("read_scenario", &load, py::arg("path"), py::arg("seed") = py::none(),
        py::arg("overrides") = py::none(),
        "Reads and validates a scenario file (raises claydem.InputError with file, line, key). "
        "overrides: keys replaced or added before the check, as `claydem run --set`: a dict "
        "{\"simulation.timestep_safety\": 0.3, \"stage.lift.max_time_s\": 2.0} or a list of "
        "\"KEY=VALUE\" strings.");
  m.def(
      "read_scenario_text",
      [](const std::string& text, const std::string& name, const std::string& base_dir,
         std::optional<uint64_t> seed, const py::object& overrides) {
        return io::read_scenario_text(text, name, base_dir, seed, override_list(overrides));
      },
      py::arg("text"), py::arg("name") = "<python>", py::arg("base_dir") = ".",
      py::arg("seed") = py::none(), py::arg("overrides") = py::none(),
      "Reads a scenario from a TOML string (overrides as for read_scenario).");

  m.def(
      "run",
      [](const scenario::Scenario& sc, const std::string& out, int threads, bool quiet,
         int64_t vtk_every) {
        run::RunOptions opt;
        opt.out_dir = out;
        opt.threads = threads;
        opt.quiet = quiet;
        opt.vtk_every = vtk_every;
        run::RunReport rep;
        {
          py::gil_scoped_release release;
          rep = field::run_scenario(sc, opt);
        }
        return json_to_py(rep.summary);
      },
      py::arg("scenario"), py::arg("out"), py::arg("threads") = 0, py::arg("quiet") = true,
      py::arg("vtk_every") = 0,
      "Runs a whole scenario (stages or [lab]) like `claydem run` and returns its summary.json "
      "as a dict; the results folder is `out`; vtk_every > 0 writes ParaView frames.");

  m.def(
      "read_study",
      [](const std::string& path) {
        const scenario::StudySpec st = io::read_study_file(path);
        py::list points;
        for (size_t p = 0; p < st.points(); ++p) {
          py::dict d;
          py::dict values;
          const std::vector<size_t> idx = st.point(p);
          for (size_t a = 0; a < st.axes.size(); ++a)
            values[py::str(st.axes[a].key)] = st.axes[a].values[idx[a]];
          d["values"] = values;
          d["overrides"] = st.run_overrides(p);
          points.append(d);
        }
        py::dict out;
        out["file"] = st.file;
        out["scenario"] = st.scenario;
        out["seeds"] = st.seeds;
        out["outputs"] = st.outputs;
        out["points"] = points;
        return out;
      },
      py::arg("path"),
      "Reads and validates a design study file (docs/study.md; every grid point's scenario is "
      "read too): its scenario, seeds, outputs and grid points, each with its axis values and "
      "the --set overrides of its runs. One run of the study in Python: "
      "run(read_scenario(s['scenario'], seed, s['points'][k]['overrides']), out).");

  m.def("read_csv", &read_csv, py::arg("path"),
        "A CSV file of a results folder (history.csv, events.csv, ...) as a dict of columns: "
        "numpy arrays for numeric columns, lists of strings otherwise.");
  m.def(
      "set_threads", [](int n) { omp_set_num_threads(n); }, py::arg("n"),
      "OpenMP threads for the following runs and steps.");
  m.def(
      "set_vector_path",
      [](const std::string& name) {
        if (!contact::set_vector_path(name))
          throw scenario::InputError("vector path \"" + name + "\": allowed " +
                                     std::string(contact::kVectorPathNames));
        return std::string(contact::vector_path());
      },
      py::arg("name"),
      "The contact kernels' vector path for what follows (auto, scalar, avx2, avx512; the same "
      "bits on each); returns the one that runs. CLAYDEM_VECTOR_PATH sets it at import.");
}

}  // namespace claydem::python
