// claydem::step::Simulation -- the model's set-up (default laws, clusters) and the step:
// neighbours -> contact forces -> wall forces -> integration -> walls -> events.
#include "claydem/step/simulation.h"

#include <omp.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <exception>
#include <numeric>
#include <stdexcept>
#include <type_traits>

#include "claydem/contact/extended_law.h"
#include "claydem/step/pass_blocks.h"

namespace claydem::step {

using contact::ContactFlag;
using core::Vec2;

void Simulation::default_laws() {
  const size_t nm = materials.size();
  laws.assign(nm * nm, {});
  for (size_t a = 0; a < nm; ++a)
    for (size_t b = 0; b < nm; ++b) {
      auto& L = laws[a * nm + b];
      L.kn = contact::series(materials[a].kn, materials[b].kn);
      L.ks = contact::series(materials[a].ks, materials[b].ks);
      L.mu = std::min(materials[a].mu, materials[b].mu);
    }
}

int32_t Simulation::add_cluster(const std::vector<core::DiscShape>& discs, double density,
                                int32_t material) {
  const core::AreaProps ap = core::union_of_discs(discs);
  auto& c = clusters;
  const int32_t b = static_cast<int32_t>(c.size());
  c.x.push_back(ap.centroid.x);
  c.y.push_back(ap.centroid.y);
  c.theta.push_back(0.0);
  for (auto* v : {&c.vx, &c.vy, &c.omega, &c.fx, &c.fy, &c.tq}) v->push_back(0.0);
  const double m = density * ap.area;
  c.mass.push_back(m);
  c.inertia.push_back(density * ap.polar_moment);
  c.first.push_back(static_cast<int32_t>(c.member_particle.size()));
  c.count.push_back(static_cast<int32_t>(discs.size()));
  for (const auto& d : discs) {
    const size_t k = particles.add_disc(d.centre.x, d.centre.y, d.r, density, material);
    particles.inv_mass[k] = 0.0;
    particles.inv_inertia[k] = 0.0;
    particles.mass_eff[k] = m;
    particles.body[k] = b;
    c.member_particle.push_back(static_cast<int32_t>(k));
    c.member_dx.push_back(d.centre.x - ap.centroid.x);
    c.member_dy.push_back(d.centre.y - ap.centroid.y);
  }
  dirty_ = true;
  return b;
}

void Simulation::log_events() {
  auto& p = particles;
  auto& c = contacts;
  for (size_t k = 0; k < c.size() && pending_events_ > 0; ++k) {
    const uint8_t f = c.flags[k];
    if (!(f & (contact::kEventTensile | contact::kEventShear))) continue;
    const int32_t i = c.i[k], j = c.j[k];
    const double dx = p.x[j] - p.x[i], dy = p.y[j] - p.y[i];
    const double dist = std::sqrt(dx * dx + dy * dy);
    const double li = p.r[i] - 0.5 * (p.r[i] + p.r[j] - dist);
    BondEvent e;
    e.step = step_count;
    e.time = time;
    e.x = p.x[i] + li * dx / dist;
    e.y = p.y[i] + li * dy / dist;
    e.id_i = std::min(p.id[i], p.id[j]);
    e.id_j = std::max(p.id[i], p.id[j]);
    e.material_i = p.material[i];
    e.material_j = p.material[j];
    e.mode = (f & contact::kEventTensile) ? FailureMode::kTensile : FailureMode::kShear;
    e.fn = c.fn[k];
    e.fs = c.fs[k];
    (e.mode == FailureMode::kTensile ? broken_tensile : broken_shear)++;
    events.push_back(e);
    c.flags[k] = static_cast<uint8_t>(f & ~(contact::kEventTensile | contact::kEventShear));
    --pending_events_;
  }
  pending_events_ = 0;
}

void Simulation::step() {
  if (!(settings.dt > 0.0)) throw std::invalid_argument("timestep must be > 0");
  if (need_rebuild()) rebuild();
  const int64_t nc = static_cast<int64_t>(contacts.size());
  const int64_t n = static_cast<int64_t>(particles.size());
  if (nc > kParallelMin && n > kParallelMin && omp_get_max_threads() > 1) {
    // Both passes in one parallel region (one fork and join a step, not two): the contact
    // pass; a barrier; the bond events logged (if any: on one thread, before any position
    // moves) and the wall sums on the master (which no share of the integration reads);
    // the integration. The same work and sums as the passes one after the other.
    contact_prepare();
    integrate_prepare();
    events_by_thread_.resize(static_cast<size_t>(omp_get_max_threads()));
    int threads_used = 1;
    std::exception_ptr failure;
#pragma omp parallel
    {
      const int t = omp_get_thread_num(), nt = omp_get_num_threads();
      int64_t events = 0;
      contact_share(t, nt, events);
      events_by_thread_[t] = events;
#pragma omp barrier
      int64_t all = 0;
      for (int s = 0; s < nt; ++s) all += events_by_thread_[s];
      if (all > 0) {  // (the same on every thread: all meet the single's barrier)
#pragma omp single
        {
          contact_finish(all);
          try {  // (an exception must not leave the region: rethrown after it)
            log_events();
          } catch (...) {
            failure = std::current_exception();
          }
        }
      }
#pragma omp master
      {
        threads_used = nt;
        if (all == 0) contact_finish(0);
        wall_forces();
      }
      integrate_share(t, nt);
    }
    if (failure) std::rethrow_exception(failure);
    integrate_finish(threads_used);
  } else {
    contact_forces();
    if (pending_events_ > 0) log_events();
    wall_forces();
    integrate();
  }
  move_walls();
  ++step_count;
  time += settings.dt;
}

}  // namespace claydem::step
