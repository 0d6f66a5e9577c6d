// claydem::contact contact stores -- flat arrays of candidate pairs with their history.
//
// ContactList holds every particle pair (i < j) closer than ri + rj + skin at the last
// neighbour build, plus every bonded pair (kept whatever its gap), sorted by (i, j).
// History (shear force, bond state) is carried across rebuilds by (i, j) identity with a
// merge-join of the old and new sorted lists, never by list slot.
// start[i]..start[i+1] are i's contacts as first member; jlist[jstart[j]..jstart[j+1]]
// are the contacts where j is the second member, in increasing i: together they give
// each particle a fixed order in which to sum its contact forces (no atomics, the same
// bits for any thread count).
// Per-contact outputs of the force pass: force on i (fx, fy; j gets the opposite) and
// the torques on i and j.
// WallContactList is the same for (particle, wall) pairs, sorted by particle then wall.
#pragma once
#include <cstddef>
#include <cstdint>
#include <vector>

namespace claydem::contact {

struct ContactList {
  std::vector<int32_t> i, j;
  std::vector<double> fs, fn;  // history: shear force; last normal force (N/m)
  std::vector<uint8_t> flags;  // ContactFlag bits
  std::vector<double> fx, fy, ti, tj;
  std::vector<int32_t> start, jstart, jlist;

  size_t size() const { return i.size(); }
  void resize(size_t n) {
    i.resize(n);
    j.resize(n);
    fs.resize(n);
    fn.resize(n);
    flags.resize(n);
    fx.resize(n);
    fy.resize(n);
    ti.resize(n);
    tj.resize(n);
  }
  // Rebuilds start/jstart/jlist for n_particles (i, j must be sorted).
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
    p.resize(n);
    w.resize(n);
    fs.resize(n);
    fn.resize(n);
    flags.resize(n);
    fx.resize(n);
    fy.resize(n);
    tq.resize(n);
  }
  void index(size_t n_particles);
};

// Replaces `list`'s pairs by the sorted new pairs (ni, nj), carrying the history of the
// pairs present in both, and keeping old bonded pairs that are absent from the new list.
// `scratch` is reused storage.
void merge_pairs(ContactList& list, const std::vector<int32_t>& ni,
                 const std::vector<int32_t>& nj, ContactList& scratch);
void merge_pairs(WallContactList& list, const std::vector<int32_t>& np,
                 const std::vector<int32_t>& nw, WallContactList& scratch);

}  // namespace claydem::contact
