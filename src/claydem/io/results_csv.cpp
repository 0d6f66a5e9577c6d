#include "claydem/io/results_csv.h"

#include <fstream>
#include <iomanip>
#include <vector>

namespace claydem::io {

void write_events(const step::Simulation& s, const std::string& path) {
  std::ofstream o(path);
  o << "step,time_s,x_m,y_m,id_i,id_j,material_i,material_j,mode,fn_N,fs_N\n";
  o << std::setprecision(10);
  for (const auto& e : s.events)
    o << e.step << "," << e.time << "," << e.x << "," << e.y << "," << e.id_i << "," << e.id_j
      << "," << s.materials[e.material_i].name << "," << s.materials[e.material_j].name << ","
      << (e.mode == step::FailureMode::kTensile ? "tensile" : "shear") << "," << e.fn << "," << e.fs
      << "\n";
  o.close();  // flushes: a full disk shows here
  if (!o) throw std::runtime_error("cannot write " + path + " (disk full?)");
}

void write_particles(const step::Simulation& s, const std::string& path) {
  const auto& p = s.particles;
  std::vector<int32_t> order(p.size());
  for (size_t i = 0; i < p.size(); ++i) order[p.id[i]] = static_cast<int32_t>(i);
  std::vector<int> broken(p.size(), 0);
  for (const auto& e : s.events) {
    ++broken[e.id_i];
    ++broken[e.id_j];
  }
  std::ofstream o(path);
  o << "id,x_m,y_m,r_m,vx_m_per_s,vy_m_per_s,theta_rad,omega_rad_per_s,material,cluster,"
       "broken_bonds\n";
  o << std::setprecision(12);
  for (size_t k = 0; k < p.size(); ++k) {
    const int32_t i = order[k];
    o << k << "," << p.x[i] << "," << p.y[i] << "," << p.r[i] << "," << p.vx[i] << "," << p.vy[i]
      << "," << p.theta[i] << "," << p.omega[i] << "," << s.materials[p.material[i]].name << ","
      << p.body[i] << "," << broken[k] << "\n";
  }
  o.close();  // flushes: a full disk shows here
  if (!o) throw std::runtime_error("cannot write " + path + " (disk full?)");
}

}  // namespace claydem::io
