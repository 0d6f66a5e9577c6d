// The claydem Python module: the barrier flow model and its pieces.
#include "bindings.h"

#include <cmath>

#include "claydem/analysis/barrier_flow.h"
#include "claydem/analysis/seal_ligament.h"

namespace claydem::python {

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
}

}  // namespace claydem::python
