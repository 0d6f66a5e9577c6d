// claydem::field crack seepage -- the steady seepage through a cracked barrier at each of its
// broken clay faces, for the water that loads them ([water] pressure = "seepage",
// field/water_load.h; docs/cover.md, "Water in the cracks").
//
// The barrier's flow model (field/barrier_tightness.h, analysis/barrier_flow.h) solves the
// steady Darcy flow through the clay, its crack network and the layer under it for a head of
// 1 between the barrier's top face and the drained base, in the reference configuration (the
// movement's start). By linearity, with the total head h_t = y_s + h (the cover's surface y_s
// with the water ponded h over it, the layers above the barrier saturated and without head
// loss) on the top face and the elevation of the drained base (pressure 0) on the base, the
// total head at a point of normalised head phi is h_b + phi (h_t - h_b). At a face at height
// D over the drained base (reference) and under a hydrostatic pressure head P = y_s + h - y
// (now), the water's pressure head is therefore
//     p / (rho_w g) = phi P - (1 - phi) D,
// P where the face is joined to the pond without head loss (phi = 1), negative (no water:
// p = 0) where it drains freely into the base (phi = 0), and in an intact layer over a
// drained base (phi = D / H) the closed form of one-dimensional steady seepage,
// rho_w g h D / H.
// phi at a face: the length-weighted mean of its network pieces' point heads where its crack
// is open (part of the network), else the pores' head at its centre (linear between the
// centres of the cells of its column, 1 on the top face, 0 on the base).
#pragma once
#include <cstdint>
#include <vector>

#include "claydem/analysis/barrier_flow.h"
#include "claydem/field/barrier_tightness.h"

namespace claydem::field {

struct FaceSeepage {
  int32_t id_i = -1, id_j = -1;  // the two discs (stable ids)
  double phi = 0.0;              // normalised head (1: the top face's, 0: the drained base's)
  double height = 0.0;           // over the drained base, reference, m
};

// The pores' normalised head at (x, y) of the flow result (reference coordinates).
double pore_head_at(const analysis::FlowResult& flow, double x, double y);

// The seepage at every broken clay face of a reading (its segments, in their order).
std::vector<FaceSeepage> face_seepage(const BarrierTightness& tightness,
                                      const BarrierTightness::Reading& reading);

}  // namespace claydem::field
