#include "claydem/io/vtk.h"

#include <bit>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <sstream>

#include "claydem/contact/extended_law.h"

#include "claydem/contact/neighbours.h"
#include "claydem/io/output_dir.h"

namespace claydem::io {

namespace {

class Xml {
 public:
  Xml() { s_.precision(17); }
  std::ostringstream& s() { return s_; }
  void begin(size_t points, size_t verts, size_t lines) {
    s_ << "<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\" version=\"1.0\" "
          "byte_order=\"LittleEndian\" header_type=\"UInt64\">\n<PolyData>\n"
       << "<Piece NumberOfPoints=\"" << points << "\" NumberOfVerts=\"" << verts
       << "\" NumberOfLines=\"" << lines << "\" NumberOfStrips=\"0\" NumberOfPolys=\"0\">\n";
  }
  void end() { s_ << "</Piece>\n</PolyData>\n</VTKFile>\n"; }
  template <class T>
  void array(const char* type, const char* name, int comps, const std::vector<T>& v) {
    s_ << "<DataArray type=\"" << type << "\" Name=\"" << name << "\" NumberOfComponents=\""
       << comps << "\" format=\"ascii\">\n";
    for (size_t k = 0; k < v.size(); ++k) s_ << v[k] << ((k + 1) % 12 == 0 ? '\n' : ' ');
    s_ << "\n</DataArray>\n";
  }
  void points(const std::vector<double>& xyz) {
    s_ << "<Points>\n";
    array("Float64", "Points", 3, xyz);
    s_ << "</Points>\n";
  }
  // Cells of `n` points each, numbered consecutively from 0 (verts: n = 1, lines: n = 2),
  // or given explicitly.
  void cells(const char* kind, const std::vector<int64_t>& conn, int per_cell) {
    std::vector<int64_t> off;
    for (size_t k = per_cell; k <= conn.size(); k += per_cell)
      off.push_back(static_cast<int64_t>(k));
    s_ << "<" << kind << ">\n";
    array("Int64", "connectivity", 1, conn);
    array("Int64", "offsets", 1, off);
    s_ << "</" << kind << ">\n";
  }

 private:
  std::ostringstream s_;
};

std::string frame_name(const char* what, int index) {
  char b[64];
  std::snprintf(b, sizeof b, "%s_%05d.vtp", what, index);
  return b;
}

// The broken bonds of the events: per disc, and per pair.
struct BrokenBonds {
  std::vector<int32_t> index_of;                      // stable id -> index
  std::vector<int32_t> broken;                        // per disc
  std::map<std::pair<int32_t, int32_t>, int> failed;  // (min id, max id) -> 2 tensile, 3 shear
};

// Broken bonds per disc and per pair (by stable id), from the events.
BrokenBonds broken_bonds(const step::Simulation& sim) {
  const auto& p = sim.particles;
  const size_t n = p.size();
  BrokenBonds b;
  b.index_of.resize(n);
  for (size_t i = 0; i < n; ++i) b.index_of[p.id[i]] = static_cast<int32_t>(i);
  b.broken.assign(n, 0);
  for (const auto& e : sim.events) {
    ++b.broken[b.index_of[e.id_i]];
    ++b.broken[b.index_of[e.id_j]];
    b.failed[{std::min(e.id_i, e.id_j), std::max(e.id_i, e.id_j)}] =
        e.mode == step::FailureMode::kTensile ? 2 : 3;
  }
  return b;
}

// The sums of (force on the disc) x (branch vector) per disc, before the division by its
// area.
struct LoveSums {
  std::vector<double> sxx, sxy, syx, syy;
};

// Love stress sums per disc over its contacts with discs and walls.
LoveSums love_sums(const step::Simulation& sim) {
  const auto& p = sim.particles;
  const size_t n = p.size();
  std::vector<double> sxx(n, 0.0), sxy(n, 0.0), syx(n, 0.0), syy(n, 0.0);
  const auto& c = sim.contacts;
  for (size_t k = 0; k < c.size(); ++k) {
    if (!(c.flags[k] & (contact::kTouching | contact::kBonded))) continue;
    const int32_t i = c.i[k], j = c.j[k];
    const double dx = p.x[j] - p.x[i], dy = p.y[j] - p.y[i];
    const double d = std::hypot(dx, dy);
    if (d <= 0.0) continue;
    const double nx = dx / d, ny = dy / d, overlap = p.r[i] + p.r[j] - d;
    const double li = p.r[i] - 0.5 * overlap, lj = p.r[j] - 0.5 * overlap;
    // force on i (fx, fy) at branch li n; on j (-fx, -fy) at branch -lj n
    const double fx = c.force[k].fx, fy = c.force[k].fy;
    sxx[i] += fx * li * nx;
    sxy[i] += fx * li * ny;
    syx[i] += fy * li * nx;
    syy[i] += fy * li * ny;
    sxx[j] += fx * lj * nx;
    sxy[j] += fx * lj * ny;
    syx[j] += fy * lj * nx;
    syy[j] += fy * lj * ny;
  }
  const auto& wc = sim.wall_contacts;
  for (size_t k = 0; k < wc.size(); ++k) {
    if (!(wc.flags[k] & contact::kTouching)) continue;
    const int32_t i = wc.p[k];
    const contact::WallGap g = contact::wall_gap(sim.walls[wc.w[k]], {p.x[i], p.y[i]});
    const double bx = g.point.x - p.x[i], by = g.point.y - p.y[i];
    sxx[i] += wc.fx[k] * bx;
    sxy[i] += wc.fx[k] * by;
    syx[i] += wc.fy[k] * bx;
    syy[i] += wc.fy[k] * by;
  }
  return {std::move(sxx), std::move(sxy), std::move(syx), std::move(syy)};
}

// The discs' centres as 3D points.
std::vector<double> disc_points(const core::Particles& p) {
  std::vector<double> xyz;
  for (size_t i = 0; i < p.size(); ++i) xyz.insert(xyz.end(), {p.x[i], p.y[i], 0.0});
  return xyz;
}

// The particles' frame: one vertex per disc with its point data.
std::string particles_vtp(const step::Simulation& sim, const BrokenBonds& bb, const LoveSums& ls,
                          const std::vector<double>& xyz) {
  const auto& p = sim.particles;
  const size_t n = p.size();
  std::vector<double> radius, vel, spin, stress;
  std::vector<int32_t> id, mat, cluster, nbroken;
  std::vector<int64_t> conn;
  for (size_t i = 0; i < n; ++i) {
    radius.push_back(p.r[i]);
    vel.insert(vel.end(), {p.vx[i], p.vy[i], 0.0});
    spin.push_back(p.omega[i]);
    id.push_back(p.id[i]);
    mat.push_back(p.material[i]);
    cluster.push_back(p.body[i]);
    nbroken.push_back(bb.broken[i]);
    const double a = M_PI * p.r[i] * p.r[i];
    // tension positive: the sum of f x l is negative for a disc squeezed by its contacts
    stress.insert(stress.end(),
                  {ls.sxx[i] / a, 0.5 * (ls.sxy[i] + ls.syx[i]) / a, 0.0,
                   0.5 * (ls.sxy[i] + ls.syx[i]) / a, ls.syy[i] / a, 0.0, 0.0, 0.0, 0.0});
    conn.push_back(static_cast<int64_t>(i));
  }
  Xml x;
  x.begin(n, n, 0);
  x.s() << "<PointData Scalars=\"radius\" Vectors=\"velocity\" Tensors=\"stress\">\n";
  x.array("Float64", "radius", 1, radius);
  x.array("Float64", "velocity", 3, vel);
  x.array("Float64", "spin", 1, spin);
  x.array("Int32", "id", 1, id);
  x.array("Int32", "material", 1, mat);
  x.array("Int32", "cluster", 1, cluster);
  x.array("Int32", "broken_bonds", 1, nbroken);
  x.array("Float64", "stress", 9, stress);
  x.s() << "</PointData>\n";
  x.points(xyz);
  x.cells("Verts", conn, 1);
  x.end();
  return x.s().str();
}

// The contacts' frame: a line per touching or bonded contact, then per failed bond, with
// their cell fields.
std::string contacts_vtp(const step::Simulation& sim, const BrokenBonds& bb,
                         const std::vector<double>& xyz) {
  const auto& p = sim.particles;
  const size_t n = p.size();
  const auto& c = sim.contacts;
  const auto& index_of = bb.index_of;
  std::vector<int64_t> lines;
  std::vector<double> fn, fs_, force, moment, aperture;
  std::vector<int32_t> state, elements;
  const bool ext = c.ext_stride > 0;  // a model with extended laws: their state too
  for (size_t k = 0; k < c.size(); ++k) {
    if (!(c.flags[k] & (contact::kTouching | contact::kBonded))) continue;
    lines.insert(lines.end(), {c.i[k], c.j[k]});
    fn.push_back(c.fn[k]);
    fs_.push_back(c.fs[k]);
    force.insert(force.end(), {c.force[k].fx, c.force[k].fy, 0.0});
    state.push_back((c.flags[k] & contact::kBonded) ? 1 : 0);
    aperture.push_back(0.0);
    if (ext) {
      const double* row = c.ext_row(k);
      const uint32_t mask = contact::ext_mask(row);
      moment.push_back(c.moment[k]);
      elements.push_back((mask & contact::kFjActive) ? std::popcount(mask & ~contact::kFjActive)
                                                     : -1);
    }
  }
  // every failed bond, whether its discs still touch or not (the cracks)
  for (const auto& [pair, st] : bb.failed) {
    lines.insert(lines.end(), {index_of[pair.first], index_of[pair.second]});
    fn.push_back(0.0);
    fs_.push_back(0.0);
    force.insert(force.end(), {0.0, 0.0, 0.0});
    state.push_back(st);
    {  // the opening between the two disc surfaces of a failed bond (0 while they touch)
      const int32_t i = index_of[pair.first], j = index_of[pair.second];
      const double d = std::hypot(p.x[j] - p.x[i], p.y[j] - p.y[i]);
      aperture.push_back(std::max(0.0, d - p.r[i] - p.r[j]));
    }
    if (ext) {
      moment.push_back(0.0);
      elements.push_back(-1);
    }
  }
  Xml x;
  x.begin(n, 0, fn.size());
  x.points(xyz);
  x.s() << "<CellData Scalars=\"bond_state\">\n";
  x.array("Float64", "fn", 1, fn);
  x.array("Float64", "fs", 1, fs_);
  x.array("Float64", "force", 3, force);
  x.array("Int32", "bond_state", 1, state);
  x.array("Float64", "aperture", 1, aperture);
  if (ext) {
    x.array("Float64", "moment", 1, moment);
    x.array("Int32", "bonded_elements", 1, elements);
  }
  x.s() << "</CellData>\n";
  x.cells("Lines", lines, 2);
  x.end();
  return x.s().str();
}

// The walls' frame: a line per wall (a line wall as a long segment across the extent) with
// its force and displacement.
std::string walls_vtp(const step::Simulation& sim, const VtkExtent& extent) {
  std::vector<double> pts, force, disp;
  std::vector<int64_t> lines;
  for (const auto& w : sim.walls) {
    core::Vec2 a = w.p0, b = w.p1;
    if (w.kind == core::WallKind::kLine) {  // clipped to the extent: a long segment
      const core::Vec2 t{-w.normal.y, w.normal.x};
      const double L = std::hypot(extent.x1 - extent.x0, extent.y1 - extent.y0);
      a = w.p0 - L * t;
      b = w.p0 + L * t;
    }
    lines.push_back(static_cast<int64_t>(pts.size() / 3));
    pts.insert(pts.end(), {a.x, a.y, 0.0});
    lines.push_back(static_cast<int64_t>(pts.size() / 3));
    pts.insert(pts.end(), {b.x, b.y, 0.0});
    force.insert(force.end(), {w.force.x, w.force.y, 0.0});
    disp.insert(disp.end(), {w.displacement.x, w.displacement.y, 0.0});
  }
  Xml x;
  x.begin(pts.size() / 3, 0, sim.walls.size());
  x.points(pts);
  x.s() << "<CellData Vectors=\"force\">\n";
  x.array("Float64", "force", 3, force);
  x.array("Float64", "displacement", 3, disp);
  x.s() << "</CellData>\n";
  x.cells("Lines", lines, 2);
  x.end();
  return x.s().str();
}

}  // namespace

std::vector<std::string> write_vtk_frame(const step::Simulation& sim, const std::string& folder,
                                         int index, const VtkExtent& extent) {
  namespace fs = std::filesystem;
  fs::create_directories(folder);
  const BrokenBonds bb = broken_bonds(sim);
  const LoveSums ls = love_sums(sim);
  const std::vector<double> xyz = disc_points(sim.particles);
  const std::string fp = frame_name("particles", index), fc = frame_name("contacts", index),
                    fw = frame_name("walls", index);
  write_file_atomic((fs::path(folder) / fp).string(), particles_vtp(sim, bb, ls, xyz));
  write_file_atomic((fs::path(folder) / fc).string(), contacts_vtp(sim, bb, xyz));
  write_file_atomic((fs::path(folder) / fw).string(), walls_vtp(sim, extent));
  return {fp, fc, fw};
}

void write_pvd(const std::string& path, const std::vector<std::pair<double, std::string>>& frames) {
  std::ostringstream s;
  s.precision(17);
  s << "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"1.0\" "
       "byte_order=\"LittleEndian\">\n<Collection>\n";
  for (const auto& [t, f] : frames)
    s << "  <DataSet timestep=\"" << t << "\" group=\"\" part=\"0\" file=\"" << f << "\"/>\n";
  s << "</Collection>\n</VTKFile>\n";
  write_file_atomic(path, s.str());
}

}  // namespace claydem::io
