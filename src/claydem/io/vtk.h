// claydem::io VTK output -- frames of the model as VTK XML PolyData files for ParaView,
// with .pvd time series (docs/scenarios.md, "ParaView output").
//
// A frame k writes three files into `folder`:
//   particles_k.vtp  one vertex per disc (z = 0): radius, velocity, spin, id, material,
//                    cluster (-1: free disc), broken_bonds (failures involving the disc so
//                    far), stress (the disc's Love stress, 9 components, tension positive,
//                    Pa: sum over its contacts of force x branch vector / disc area)
//   contacts_k.vtp   one line per contact that carries a force or a bond, centre to centre:
//                    fn (elastic normal force, compression > 0, N/m), fs (N/m), force (on
//                    the first disc, N/m), bond_state (0 no bond, 1 intact); in a model
//                    with extended laws (contact/extended_law.h) also moment (the
//                    contact's moment on the first disc, N m/m) and bonded_elements (a
//                    flat joint's intact elements, -1 for other contacts); then one line
//                    per failed bond so far (bond_state 2 broken in tension, 3 in shear;
//                    forces 0), whether its discs still touch or not: the cracks
//   walls_k.vtp      one line per wall (line walls clipped to `extent`): force (of the
//                    particles on it, N/m), displacement (m)
// Numbers are written in ASCII with 17 significant digits (values read back exactly).
// Each file goes through a temporary name and a rename.
#pragma once
#include <string>
#include <utility>
#include <vector>

#include "claydem/step/simulation.h"

namespace claydem::io {

struct VtkExtent {
  double x0, y0, x1, y1;  // where line walls are drawn
};

// Writes frame `index` into `folder` (created if needed); returns the three file names
// (relative to `folder`).
std::vector<std::string> write_vtk_frame(const step::Simulation& sim, const std::string& folder,
                                         int index, const VtkExtent& extent);

// A .pvd collection: (time, file) in order.
void write_pvd(const std::string& path, const std::vector<std::pair<double, std::string>>& frames);

}  // namespace claydem::io
