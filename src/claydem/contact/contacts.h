// claydem::contact contact stores -- flat arrays of candidate pairs with their history.
//
// ContactList holds every particle pair (i < j) closer than ri + rj + skin at the last
// neighbour build, plus every bonded pair (kept whatever its gap), sorted by (i, j).
// History (shear force, bond state) is carried across rebuilds by (i, j) identity with a
// merge-join of the old and new sorted lists, never by list slot.
// start[i]..start[i+1] are i's contacts as first member; jlist[jstart[j]..jstart[j+1]]
// are the contacts where j is the second member, in increasing i: together they give
// each particle a fixed order in which to sum its contact forces (no atomics, the same
// bits for any thread count); jlow[s] is the low byte of the j of contact jlist[s] (its
// place within a block of 256 particles, without a load through the contact).
// Per-contact outputs of the force pass (PairForce): force on i (fx, fy; j gets the
// opposite) and the torques on i and j, side by side in one 32-byte record, so that the
// integration's gather of a contact's outputs touches one cache line, not four.
// WallContactList is the same for (particle, wall) pairs, sorted by particle then wall.
#pragma once
#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

namespace claydem::contact {

struct PairForce {
  double fx = 0.0, fy = 0.0;  // force on i (j gets the opposite)
  double ti = 0.0, tj = 0.0;  // torques on i and on j
};

struct ContactList {
  std::vector<int32_t> i, j;
  std::vector<double> fs, fn;  // history: shear force; last normal force (N/m)
  std::vector<uint8_t> flags;  // ContactFlag bits
  std::vector<PairForce> force;
  std::vector<int32_t> start, jstart, jlist;
  std::vector<uint8_t> jlow;
  // Each pair's law, material(i) * nm + material(j), where the model has several
  // materials (else empty): derived from the pairs and the particles' materials at each
  // neighbour rebuild (Simulation::refresh_pair_laws), not part of the history.
  std::vector<uint16_t> law;
  // The law terms' per-contact state (contact/term_row.h), ext_stride doubles a contact;
  // stride 0 and no rows where no law of the model is extended. History, carried like fs.
  // With rows, each contact's moment too (on i, -moment on j).
  int32_t ext_stride = 0;
  std::vector<double> ext, moment;

  size_t size() const { return i.size(); }
  double* ext_row(size_t k) { return ext.data() + k * static_cast<size_t>(ext_stride); }
  const double* ext_row(size_t k) const { return ext.data() + k * static_cast<size_t>(ext_stride); }
  void resize(size_t n) {
    resize_history(n);
    resize_outputs(n);
  }
  // The pairs and their history (carried across rebuilds) ...
  void resize_history(size_t n) {
    i.resize(n);
    j.resize(n);
    fs.resize(n);
    fn.resize(n);
    flags.resize(n);
    ext.resize(n * static_cast<size_t>(ext_stride));
    moment.resize(ext_stride > 0 ? n : 0);
  }
  void swap_history(ContactList& o) {
    i.swap(o.i);
    j.swap(o.j);
    fs.swap(o.fs);
    fn.swap(o.fn);
    flags.swap(o.flags);
    ext.swap(o.ext);
    moment.swap(o.moment);
    std::swap(ext_stride, o.ext_stride);
  }
  // Gives every contact a row of `stride` doubles (the old rows' first columns kept).
  void set_ext_stride(int32_t stride);
  // ... and the outputs of the force pass (recomputed every step), zero until the next
  // pass: a scratch list used to merge or reorder holds no outputs, so the contact
  // arrays are not held twice.
  // (the forces are the step's output, rewritten before they are read: where the list
  // outgrows them they are freed before their new room is taken, never copied, and that
  // room is the size plus 1/16, as the history's)
  void resize_outputs(size_t n) {
    if (n > force.capacity()) {
      force = {};
      force.reserve(n + n / 16);
    }
    force.assign(n, PairForce{});
  }
  // Rebuilds start/jstart/jlist/jlow for n_particles (i, j must be sorted).
  void index(size_t n_particles);

 private:
  std::vector<int32_t> scratch_fill_;
};

struct WallContactList {
  std::vector<int32_t> p, w;
  std::vector<double> fs, fn;
  std::vector<uint8_t> flags;
  std::vector<double> fx, fy, tq;  // force and torque on the particle
  std::vector<int32_t> start;      // per particle range

  size_t size() const { return p.size(); }
  void resize(size_t n) {
    resize_history(n);
    resize_outputs(n);
  }
  void resize_history(size_t n) {
    p.resize(n);
    w.resize(n);
    fs.resize(n);
    fn.resize(n);
    flags.resize(n);
  }
  void swap_history(WallContactList& o) {
    p.swap(o.p);
    w.swap(o.w);
    fs.swap(o.fs);
    fn.swap(o.fn);
    flags.swap(o.flags);
  }
  void resize_outputs(size_t n) {
    fx.assign(n, 0.0);
    fy.assign(n, 0.0);
    tq.assign(n, 0.0);
  }
  void index(size_t n_particles);
};

// Replaces `list`'s pairs by the sorted new pairs (ni, nj), carrying the history of the
// pairs present in both, and keeping old bonded pairs that are absent from the new list.
// In place (no second copy of the list's arrays). The force outputs are resized, not
// carried (the next force pass writes every one of them).
void merge_pairs(ContactList& list, const std::vector<int32_t>& ni, const std::vector<int32_t>& nj);
void merge_pairs(WallContactList& list, const std::vector<int32_t>& np,
                 const std::vector<int32_t>& nw);

}  // namespace claydem::contact
