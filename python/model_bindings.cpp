// The claydem Python module: Model, its stages, particles, contacts and checks.
#include "bindings.h"

#include <bit>
#include <cmath>

#include "claydem/contact/extended_law.h"
#include "model.h"

namespace claydem::python {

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
             d["applied_work"] = e.applied_work;
             return d;
           })
      .def("unbalanced_ratio", [](Model& s) { return s.sim().unbalanced_ratio(); })
      .def("bonds_intact", [](Model& s) { return s.sim().bonds_intact(); })
      .def("broken_bonds", [](Model& s) { return s.sim().broken_tensile + s.sim().broken_shear; })
      .def("state_hash", [](Model& s) { return s.sim().state_hash(); });
}

}  // namespace claydem::python
