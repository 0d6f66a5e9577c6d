// The claydem Python module (pybind11): load or build a scenario, run it whole or stage by
// stage, read the particle and contact arrays as numpy arrays, drive a loading loop from
// Python. docs/python.md is the guide; examples/ uses it; tests/python/ tests it.
//
// Arrays: Model.particles() returns numpy views of the live particle arrays (no copy): they
// stay valid for the Model's lifetime (the store keeps its storage when it is reordered for
// locality), and writing into them changes the model (e.g. velocities). The order of the
// rows may change after a step (reordering by cell): `id` gives each row's identity.
// Contacts, events and walls are returned as copies (their arrays are rebuilt as contacts
// come and go).
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <bit>

#include <omp.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "claydem/analysis/barrier_flow.h"
#include "claydem/analysis/seal_ligament.h"
#include "claydem/contact/extended_law.h"
#include "claydem/core/version.h"
#include "claydem/field/scenario_run.h"
#include "claydem/io/scenario_reader.h"
#include "claydem/io/study_reader.h"
#include "claydem/io/table.h"
#include "claydem/lab/laboratory.h"
#include "claydem/run/build.h"
#include "claydem/run/sanity.h"
#include "claydem/run/stage_loop.h"

namespace py = pybind11;
using namespace claydem;

namespace {

// A numpy view of `v` that keeps `owner` alive.
template <class T>
py::array_t<T> view(std::vector<T>& v, py::handle owner) {
  return py::array_t<T>({static_cast<py::ssize_t>(v.size())}, {static_cast<py::ssize_t>(sizeof(T))},
                        v.data(), owner);
}
template <class T>
py::array_t<T> copy(const std::vector<T>& v) {
  py::array_t<T> a(static_cast<py::ssize_t>(v.size()));
  std::copy(v.begin(), v.end(), a.mutable_data());
  return a;
}

py::object json_to_py(const nlohmann::json& j) {
  return py::module_::import("json").attr("loads")(j.dump());
}

// A Python value as TOML text, for an override: bool, int, float, str, or a list of those.
std::string toml_text(const py::handle& v) {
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
std::vector<std::string> override_list(const py::object& overrides) {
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

scenario::Scenario load(const std::string& path, std::optional<uint64_t> seed,
                        const py::object& overrides) {
  return io::read_scenario_file(path, seed, override_list(overrides));
}

class Model {
 public:
  explicit Model(scenario::Scenario sc, bool quiet) : sc_(std::move(sc)), quiet_(quiet) {
    if (sc_.lab.enabled)
      throw std::invalid_argument(sc_.file +
                                  ": a [lab] scenario runs with claydem.run(), not as a Model");
    sim_ = run::build_simulation(sc_, quiet);
    region_ = run::model_region(sim_);
  }

  step::Simulation& sim() { return sim_; }
  const scenario::Scenario& scenario() const { return sc_; }

  int stage_index(const py::object& stage) const {
    if (py::isinstance<py::int_>(stage)) {
      const int k = stage.cast<int>();
      if (k < 0 || static_cast<size_t>(k) >= sc_.stages.size())
        throw py::index_error("stage " + std::to_string(k) + " of " +
                              std::to_string(sc_.stages.size()));
      return k;
    }
    const std::string name = stage.cast<std::string>();
    for (size_t k = 0; k < sc_.stages.size(); ++k)
      if (sc_.stages[k].name == name) return static_cast<int>(k);
    throw py::key_error("no stage '" + name + "' in " + sc_.file);
  }

  // The stage's start actions (damping, wall controls, timestep, bonds).
  int64_t start_stage(const py::object& stage) {
    current_ = stage_index(stage);
    step0_ = sim_.step_count;
    t0_ = sim_.time;
    double installed = 0.0;
    const int64_t bonds = run::begin_stage(sc_, sc_.stages[current_], sim_, &installed);
    history_.bonds_installed(installed);
    return bonds;
  }

  void step(int64_t n) {
    if (sim_.settings.dt <= 0.0) sim_.settings.dt = run::scenario_timestep(sc_, sim_);
    py::gil_scoped_release release;
    for (int64_t k = 0; k < n; ++k) sim_.step();
  }

  // Runs the stage to its stop criterion; returns why it stopped. `callback(model, n)`,
  // if given, is called every `every` steps (a custom controller or a recorder).
  std::string run_stage(const py::object& stage, const py::object& callback, int64_t every,
                        const py::object& self) {
    start_stage(stage);
    const scenario::StageSpec& st = sc_.stages[current_];
    // The Python side of the stage loop: the callback every `every` steps (it stops the
    // stage by returning True) and Ctrl-C, each with the GIL taken for the call only.
    struct PythonHooks : run::StageObserver {
      const py::object& callback;
      const py::object& self;
      int64_t every;
      PythonHooks(const py::object& c, const py::object& s, int64_t e)
          : callback(c), self(s), every(e) {}
      std::string after_step(run::StageView& v) override {
        if (callback.is_none() || every <= 0 || v.n % every != 0) return {};
        py::gil_scoped_acquire gil;
        const py::object r = callback(self, v.n);
        return !r.is_none() && r.cast<bool>() ? "callback" : "";
      }
      void going_on(run::StageView& v) override {
        if ((v.n & 15) != 0) return;
        py::gil_scoped_acquire gil;
        if (PyErr_CheckSignals() != 0) throw py::error_already_set();
      }
    } hooks(callback, self, every);
    const double stable_dt = sim_.estimate_timestep(1.0);
    run::SanityWatch sanity(sc_.file, region_, stable_dt, st.history_every, st.check_every);
    // the energy balance's blow-up check, as the command's runs have it (no history.csv)
    history_.set_stage(st.history_every, st.check_every, stable_dt);
    run::StageLoop loop(sim_, st.name, sc_.file, quiet_);
    loop.observe(sanity).observe(history_).observe(hooks).stop_when(run::stage_stop_rule(st, t0_));
    loop.budget(st.max_steps, st.max_time, st.stop_unbalanced_ratio > 0.0);
    py::gil_scoped_release release;
    return loop.run().stop.text;
  }

 private:
  scenario::Scenario sc_;
  bool quiet_ = true;
  step::Simulation sim_;
  run::Region region_{};
  run::History history_{sc_.file, {}};
  int current_ = -1;
  int64_t step0_ = 0;
  double t0_ = 0.0;
};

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

void bind_scenario(py::module_& m) {
  py::class_<scenario::Scenario>(m, "Scenario", "A validated scenario (claydem.read_scenario).")
      .def_readonly("file", &scenario::Scenario::file)
      .def_readonly("title", &scenario::Scenario::title)
      .def_readonly("seed", &scenario::Scenario::seed)
      .def_readonly("timestep_safety", &scenario::Scenario::timestep_safety)
      .def_readonly("overrides", &scenario::Scenario::overrides)
      .def_property_readonly("is_lab", [](const scenario::Scenario& s) { return s.lab.enabled; })
      .def_property_readonly("walls",
                             [](const scenario::Scenario& s) {
                               std::vector<std::string> n;
                               for (const auto& w : s.walls) n.push_back(w.name);
                               return n;
                             })
      .def_property_readonly(
          "cover",
          [](const scenario::Scenario& s) -> py::object {
            // the [cover] as generated: its layers bottom-up (None without a [cover])
            if (!s.cover.enabled) return py::none();
            py::list layers;
            for (const auto& l : s.cover.layers) {
              py::dict d;
              d["name"] = l.name;
              d["material"] = s.materials[l.material].name;
              d["bottom_m"] = l.bottom;
              d["thickness_m"] = l.thickness;
              d["particles"] = l.count;
              d["bonded"] = l.bonded;
              d["barrier"] = l.barrier;
              layers.append(d);
            }
            py::dict c;
            c["mode"] = scenario::movement_names(s.cover.movement).mode;
            c["width_m"] = s.cover.width;
            c["movement_width_m"] = s.cover.movement_width;
            c["movement_m"] = s.cover.movement_end;
            c["surcharge_kPa"] = 1e-3 * s.cover.surcharge_Pa;
            c["layers"] = layers;
            return c;
          },
          "The [cover] as generated (mode, widths, surcharge, layers bottom-up), or None.")
      .def_property_readonly("stages",
                             [](const scenario::Scenario& s) {
                               std::vector<std::string> n;
                               for (const auto& st : s.stages) n.push_back(st.name);
                               return n;
                             })
      .def_property_readonly("materials", [](const scenario::Scenario& s) {
        std::vector<std::string> n;
        for (const auto& mt : s.materials) n.push_back(mt.name);
        return n;
      });
}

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
}

// The barrier flow model and its pieces.
void bind_flow(py::module_& m) {
  m.def(
      "barrier_flow",
      [](py::sequence box, int nx, int ny, double k_clay, const py::dict& cracks,
         py::sequence window, double below_thickness, double k_below, double k_interface,
         int below_ny, double join) {
        // cracks: numpy arrays (or lists) x, y, tx, ty, length, aperture of equal length
        const auto col = [&](const char* k) { return cracks[k].cast<std::vector<double>>(); };
        const auto x = col("x"), y = col("y"), tx = col("tx"), ty = col("ty"), len = col("length"),
                   ap = col("aperture");
        for (const auto* v : {&y, &tx, &ty, &len, &ap})
          if (v->size() != x.size())
            throw std::invalid_argument("cracks: arrays of unequal length");
        std::vector<analysis::CrackSegment> seg;
        for (size_t k = 0; k < x.size(); ++k)
          seg.push_back({x[k], y[k], tx[k], ty[k], len[k], ap[k]});
        const analysis::FlowGrid g{box[0].cast<double>(),
                                   box[1].cast<double>(),
                                   box[2].cast<double>(),
                                   box[3].cast<double>(),
                                   nx,
                                   ny};
        analysis::FlowOptions o;
        o.window_x0 = window[0].cast<double>();
        o.window_x1 = window[1].cast<double>();
        o.below = {below_thickness, k_below, k_interface, below_ny};
        o.join_tolerance_m = join;
        analysis::FlowResult r;
        analysis::SealLigament lig;
        {
          py::gil_scoped_release release;  // (no Python object touched inside)
          r = analysis::solve_barrier_flow(g, k_clay, seg, o);
          lig = analysis::seal_ligament(r, g, k_clay, seg, o);
        }
        py::dict out;
        out["k_eq"] = r.k_eq;
        out["q_total"] = r.q_total;
        out["q_window"] = r.q_window;
        out["q_network_in"] = r.q_network_in;
        const std::vector<py::ssize_t> shape{r.cells.rows(), nx};
        py::array_t<double> head(shape), k(shape);
        std::copy(r.head.begin(), r.head.end(), head.mutable_data());
        std::copy(r.k.begin(), r.k.end(), k.mutable_data());
        out["head"] = head;
        out["k"] = k;
        out["row_y"] = r.cells.row_y;
        out["segment_flow"] = r.segment_flow;
        py::list pieces;
        for (size_t q = 0; q < r.network.pieces.size(); ++q) {
          const auto& pc = r.network.pieces[q];
          const auto &a = r.network.points[pc.a], &b = r.network.points[pc.b];
          pieces.append(py::make_tuple(a.x, a.y, b.x, b.y, pc.segment, r.piece_flow[q]));
        }
        out["pieces"] = pieces;  // (xa, ya, xb, yb, segment, flow from a to b)
        py::dict seal;
        seal["length"] = lig.length_m;
        seal["cracked_through"] = lig.cracked_through;
        py::list st;
        for (const auto& t : lig.stretches) st.append(py::make_tuple(t.x0, t.y0, t.x1, t.y1));
        seal["stretches"] = st;
        seal["k_eq_without"] = lig.k_eq_without >= 0.0 ? py::object(py::float_(lig.k_eq_without))
                                                       : py::object(py::none());
        out["seal"] = seal;
        return out;
      },
      py::arg("box"), py::arg("nx"), py::arg("ny"), py::arg("k_clay"), py::arg("cracks"),
      py::arg("window") = py::make_tuple(0.0, 0.0), py::arg("below_thickness") = 0.0,
      py::arg("k_below") = 0.0, py::arg("k_interface") = 0.0, py::arg("below_ny") = 0,
      py::arg("join") = -1.0,
      "The barrier flow model (docs/cap_cover.md, \"Barrier tightness\"): the clay layer's box "
      "(x0, y0, x1, y1) as nx x ny cells of conductivity k_clay (m/s), crack segments as a dict "
      "of arrays x, y, tx, ty, length, aperture (hydraulic, m) joined into a network of "
      "channels (ends closer than `join` m join; < 0: a quarter of a cell); head 1 m on the top "
      "face; under the barrier, below_thickness m of conductivity k_below (its first row "
      "k_interface, 0: k_below; below_ny rows, 0: as the barrier's) down to a drained base, or "
      "(below_thickness 0) the barrier's bottom face drained. Returns k_eq (m/s), q_total and "
      "q_window (m^3/s per m leaving the base, and between window[0] and window[1]), "
      "q_network_in, head and k per cell (rows x nx arrays, bottom-up; row_y their edges), "
      "segment_flow, pieces and seal (the ligament: length, stretches, k_eq_without).");
  m.def(
      "hydraulic_aperture",
      [](double gap, double ratio, double max_m, double closure_kPa, double sigma_kPa) {
        return analysis::HydraulicApertureLaw{ratio, max_m, 1e3 * closure_kPa}(gap,
                                                                               1e3 * sigma_kPa);
      },
      py::arg("gap"), py::arg("ratio") = 1.0, py::arg("max") = 43e-6, py::arg("closure_kPa") = 0.0,
      py::arg("sigma_kPa") = 0.0,
      "The hydraulic aperture (m) of a crack of mechanical gap `gap` (m): min(ratio gap, max) / "
      "(1 + sigma / closure), the [cap_cover] aperture law.");
  m.def("cubic_law_transmissivity", &analysis::cubic_law_transmissivity, py::arg("aperture"),
        "rho_w g a^3 / (12 mu_w) (m^2/s) of a parallel-plate channel of aperture a (m).");
  m.def("read_csv", &read_csv, py::arg("path"),
        "A CSV file of a results folder (history.csv, events.csv, ...) as a dict of columns: "
        "numpy arrays for numeric columns, lists of strings otherwise.");
  m.def(
      "set_threads", [](int n) { omp_set_num_threads(n); }, py::arg("n"),
      "OpenMP threads for the following runs and steps.");
}

void bind_model_contacts(py::class_<Model>& model);
void bind_model_events(py::class_<Model>& model);

// Model: its construction, state, stages and particles.
void bind_model(py::module_& m) {
  py::class_<Model> model(m, "Model",
                          "A built model (particles generated, walls placed) to step and inspect.");
  model.def(py::init<scenario::Scenario, bool>(), py::arg("scenario"), py::arg("quiet") = true)
      .def_property_readonly("scenario", &Model::scenario)
      .def_property_readonly("time", [](Model& s) { return s.sim().time; })
      .def_property_readonly("step_count", [](Model& s) { return s.sim().step_count; })
      .def_property(
          "dt", [](Model& s) { return s.sim().settings.dt; },
          [](Model& s, double dt) {
            if (!(dt > 0.0)) throw py::value_error("dt must be > 0");
            s.sim().settings.dt = dt;
          })
      .def_property_readonly("stable_dt", [](Model& s) { return s.sim().estimate_timestep(1.0); })
      .def("start_stage", &Model::start_stage, py::arg("stage"),
           "Applies a stage's start (damping, wall controls, timestep, bonds); returns the bonds "
           "installed.")
      .def("step", &Model::step, py::arg("n") = 1, "Advances n steps.")
      .def(
          "run_stage",
          [](py::object self, const py::object& stage, const py::object& callback, int64_t every) {
            return self.cast<Model&>().run_stage(stage, callback, every, self);
          },
          py::arg("stage"), py::arg("callback") = py::none(), py::arg("every") = 100,
          "Runs a stage to its stop criterion; callback(model, n) every `every` steps may steer "
          "it, and stops it by returning True. Returns why it stopped.")
      .def(
          "particles",
          [](py::object self) {
            auto& p = self.cast<Model&>().sim().particles;
            py::dict d;
            d["x"] = view(p.x, self);
            d["y"] = view(p.y, self);
            d["vx"] = view(p.vx, self);
            d["vy"] = view(p.vy, self);
            d["theta"] = view(p.theta, self);
            d["omega"] = view(p.omega, self);
            d["fx"] = view(p.fx, self);
            d["fy"] = view(p.fy, self);
            d["r"] = view(p.r, self);
            d["material"] = view(p.material, self);
            d["cluster"] = view(p.body, self);
            d["id"] = view(p.id, self);
            // identities and memberships are read-only: writing them would corrupt the model
            for (const char* k : {"material", "cluster", "id"})
              d[k].attr("setflags")(py::arg("write") = false);
            return d;
          },
          "The particle arrays as numpy views (no copy): x, y, vx, vy, theta, omega, fx, fy, r, "
          "material, cluster (-1: free disc), id (the last three read-only).");
  bind_model_contacts(model);
  bind_model_events(model);
}

// Model: its contacts.
void bind_model_contacts(py::class_<Model>& model) {
  model.def(
      "contacts",
      [](Model& s) {
        const auto& c = s.sim().contacts;
        const auto& id = s.sim().particles.id;
        std::vector<int32_t> ii(c.size()), jj(c.size());
        std::vector<uint8_t> bonded(c.size()), touching(c.size());
        for (size_t k = 0; k < c.size(); ++k) {
          ii[k] = id[c.i[k]];
          jj[k] = id[c.j[k]];
          bonded[k] = (c.flags[k] & contact::kBonded) != 0;
          touching[k] = (c.flags[k] & contact::kTouching) != 0;
        }
        py::dict d;
        d["id_i"] = copy(ii);
        d["id_j"] = copy(jj);
        d["fn"] = copy(c.fn);
        d["fs"] = copy(c.fs);
        std::vector<double> fx(c.size()), fy(c.size());
        for (size_t k = 0; k < c.size(); ++k) {
          fx[k] = c.force[k].fx;
          fy[k] = c.force[k].fy;
        }
        d["fx"] = copy(fx);
        d["fy"] = copy(fy);
        d["bonded"] = copy(bonded).attr("astype")("bool");
        d["touching"] = copy(touching).attr("astype")("bool");
        // the extended laws' state (contact/extended_law.h): the moment on i, a flat
        // joint's intact elements (-1: not a flat joint); zeros and -1 without them
        std::vector<double> moment(c.size(), 0.0);
        std::vector<int32_t> elements(c.size(), -1);
        if (c.ext_stride > 0)
          for (size_t k = 0; k < c.size(); ++k) {
            const double* row = c.ext_row(k);
            const uint32_t mask = contact::ext_mask(row);
            moment[k] = c.moment[k];
            if (mask & contact::kFjActive) elements[k] = std::popcount(mask & ~contact::kFjActive);
          }
        d["moment"] = copy(moment);
        d["bonded_elements"] = copy(elements);
        // a broken bond's opening between the two disc surfaces (0: intact, never bonded
        // or touching again)
        const auto& p = s.sim().particles;
        std::vector<double> aperture(c.size(), 0.0);
        for (size_t k = 0; k < c.size(); ++k)
          if ((c.flags[k] & contact::kWasBonded) && !(c.flags[k] & contact::kBonded)) {
            const int32_t i = c.i[k], j = c.j[k];
            aperture[k] =
                std::max(0.0, std::hypot(p.x[j] - p.x[i], p.y[j] - p.y[i]) - p.r[i] - p.r[j]);
          }
        d["aperture"] = copy(aperture);
        return d;
      },
      "The candidate contacts (copies): particle ids, elastic normal force fn (compression > "
      "0), shear force fs, force on i (fx, fy), bonded, touching, moment, bonded_elements, "
      "aperture (a broken bond's opening between the disc surfaces, m).");
}

// Model: its bond failures, energies and checks.
void bind_model_events(py::class_<Model>& model) {
  model
      .def(
          "events",
          [](Model& s) {
            const auto& ev = s.sim().events;
            std::vector<double> step, time, x, y, fn, fs;
            std::vector<int32_t> i, j;
            std::vector<std::string> mode;
            for (const auto& e : ev) {
              step.push_back(static_cast<double>(e.step));
              time.push_back(e.time);
              x.push_back(e.x);
              y.push_back(e.y);
              fn.push_back(e.fn);
              fs.push_back(e.fs);
              i.push_back(e.id_i);
              j.push_back(e.id_j);
              mode.push_back(e.mode == step::FailureMode::kTensile ? "tensile" : "shear");
            }
            py::dict d;
            d["step"] = copy(step);
            d["time"] = copy(time);
            d["x"] = copy(x);
            d["y"] = copy(y);
            d["id_i"] = copy(i);
            d["id_j"] = copy(j);
            d["fn"] = copy(fn);
            d["fs"] = copy(fs);
            d["mode"] = mode;
            return d;
          },
          "Every bond failure so far (as events.csv).")
      .def(
          "walls",
          [](Model& s) {
            py::list out;
            for (const auto& w : s.sim().walls) {
              py::dict d;
              d["name"] = w.name;
              d["force"] = py::make_tuple(w.force.x, w.force.y);
              d["displacement"] = py::make_tuple(w.displacement.x, w.displacement.y);
              d["velocity"] = py::make_tuple(w.velocity.x, w.velocity.y);
              d["contacts"] = w.contacts;
              out.append(d);
            }
            return out;
          },
          "Every wall: name, force the particles exert on it (N/m), displacement, velocity, "
          "contacts.")
      .def(
          "set_wall_velocity",
          [](Model& s, const std::string& name, double vx, double vy) {
            for (auto& w : s.sim().walls)
              if (w.name == name) {
                w.control = core::WallControl::kVelocity;
                w.ramp_duration = 0.0;
                w.velocity = {vx, vy};
                return;
              }
            throw py::key_error("no wall '" + name + "'");
          },
          py::arg("name"), py::arg("vx"), py::arg("vy"),
          "Prescribes a wall's velocity (m/s) from now on: a loading loop in Python.")
      .def("energies",
           [](Model& s) {
             const auto e = s.sim().energies();
             py::dict d;
             d["kinetic"] = e.kinetic;
             d["strain"] = e.strain;
             d["potential"] = e.potential;
             d["damping"] = e.damping;
             d["friction"] = e.friction;
             d["wall_work"] = e.wall_work;
             d["bond_strain"] = e.bond_strain;
             d["bond_released"] = e.bond_released;
             return d;
           })
      .def("unbalanced_ratio", [](Model& s) { return s.sim().unbalanced_ratio(); })
      .def("bonds_intact", [](Model& s) { return s.sim().bonds_intact(); })
      .def("broken_bonds", [](Model& s) { return s.sim().broken_tensile + s.sim().broken_shear; })
      .def("state_hash", [](Model& s) { return s.sim().state_hash(); });
}

}  // namespace

PYBIND11_MODULE(claydem, m) {
  m.doc() = "claydem: discrete element engine and virtual laboratory for cohesive soils";
  m.attr("__version__") = core::kVersion;

  py::register_exception<scenario::InputError>(m, "InputError", PyExc_ValueError);
  py::register_exception<run::RunError>(m, "RunError", PyExc_RuntimeError);
  bind_scenario(m);
  bind_runs(m);
  bind_flow(m);
  bind_model(m);
}
