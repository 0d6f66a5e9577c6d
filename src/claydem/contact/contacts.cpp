#include "claydem/contact/contacts.h"

#include <algorithm>
#include <type_traits>

#include "claydem/contact/laws.h"

namespace claydem::contact {

void ContactList::index(size_t n_particles) {
  const size_t nc = size();
  start.assign(n_particles + 1, 0);
  jstart.assign(n_particles + 1, 0);
  for (size_t c = 0; c < nc; ++c) {
    ++start[i[c] + 1];
    ++jstart[j[c] + 1];
  }
  for (size_t k = 0; k < n_particles; ++k) {
    start[k + 1] += start[k];
    jstart[k + 1] += jstart[k];
  }
  jlist.resize(nc);
  jlow.resize(nc);
  // Contacts are visited in (i, j) order, so each j's list comes out sorted by i.
  std::vector<int32_t>& fill = scratch_fill_;
  fill.assign(jstart.begin(), jstart.end() - 1);
  for (size_t c = 0; c < nc; ++c) {
    const int32_t s = fill[j[c]]++;
    jlist[s] = static_cast<int32_t>(c);
    jlow[s] = static_cast<uint8_t>(j[c] & 0xFF);
  }
}

void WallContactList::index(size_t n_particles) {
  start.assign(n_particles + 1, 0);
  for (size_t c = 0; c < size(); ++c) ++start[p[c] + 1];
  for (size_t k = 0; k < n_particles; ++k) start[k + 1] += start[k];
}

namespace {
// Grows v to n entries; where that needs more room, to exactly n plus 1/16 (the standard
// growth doubles the capacity, and with it the memory of a contact array).
template <class T>
void grow_to(std::vector<T>& v, size_t n) {
  if (n > v.capacity()) v.reserve(n + n / 16);
  v.resize(n);
}

// The merge-join of the (a, b)-sorted old list with the (a, b)-sorted new pairs, in place:
// no second copy of the list. First the old entries that survive (those in the new list,
// and bonded ones absent from it) are moved down over those that do not (a write never
// passes its read). Then, from the back, each output goes to its final place: a new pair
// with its matching old entry's history or none, or a surviving bonded pair. There, the
// write index never falls below the read index of the old entries (every old entry still
// to read that is also in the new list has its own new pair still to write), so no old
// entry is overwritten before it is read. The same pairs, order and history as a merge
// into fresh arrays.
template <class List>
void merge_impl(List& list, std::vector<int32_t> List::*A, std::vector<int32_t> List::*B,
                const std::vector<int32_t>& na, const std::vector<int32_t>& nb) {
  auto& oa = list.*A;
  auto& ob = list.*B;
  auto& fs = list.fs;
  auto& fn = list.fn;
  auto& flags = list.flags;
  // (the extended laws' rows travel with their contacts, for the pair list alone)
  double* ext = nullptr;
  double* mom = nullptr;
  size_t stride = 0;
  if constexpr (std::is_same_v<List, ContactList>) stride = static_cast<size_t>(list.ext_stride);
  const auto move_row = [&](size_t to, size_t from) {
    if (stride && to != from) {
      std::copy_n(ext + from * stride, stride, ext + to * stride);
      mom[to] = mom[from];
    }
  };
  const auto clear_row = [&](size_t at) {
    if (stride) {
      std::fill_n(ext + at * stride, stride, 0.0);
      mom[at] = 0.0;
    }
  };
  if constexpr (std::is_same_v<List, ContactList>) {
    ext = list.ext.data();
    mom = list.moment.data();
  }
  const size_t no = oa.size(), nn = na.size();
  auto less = [](int32_t a1, int32_t b1, int32_t a2, int32_t b2) {
    return a1 < a2 || (a1 == a2 && b1 < b2);
  };
  size_t keep = 0, matched = 0;
  for (size_t o = 0, n = 0; o < no; ++o) {
    while (n < nn && less(na[n], nb[n], oa[o], ob[o])) ++n;
    const bool in_new = n < nn && na[n] == oa[o] && nb[n] == ob[o];
    if (!in_new && !(flags[o] & kBonded)) continue;
    matched += in_new ? 1 : 0;
    if (keep != o) {
      oa[keep] = oa[o];
      ob[keep] = ob[o];
      fs[keep] = fs[o];
      fn[keep] = fn[o];
      flags[keep] = flags[o];
      move_row(keep, o);
    }
    ++keep;
  }
  const size_t total = nn + (keep - matched);
  grow_to(oa, total);
  grow_to(ob, total);
  grow_to(fs, total);
  grow_to(fn, total);
  grow_to(flags, total);
  if constexpr (std::is_same_v<List, ContactList>) {
    grow_to(list.ext, total * stride);
    grow_to(list.moment, stride ? total : 0);
    ext = list.ext.data();
    mom = list.moment.data();
  }
  // from the back; o and k count the entries left to place (old kept, and outputs)
  size_t o = keep, n = nn, k = total;
  while (n > 0) {
    const size_t m = n - 1;
    if (o > 0 && less(na[m], nb[m], oa[o - 1], ob[o - 1])) {
      // the last old entry comes after every new pair left: a bonded pair not in the list
      --o;
      --k;
      oa[k] = oa[o];
      ob[k] = ob[o];
      fs[k] = fs[o];
      fn[k] = fn[o];
      flags[k] = flags[o];
      move_row(k, o);
      continue;
    }
    --k;
    const bool match = o > 0 && oa[o - 1] == na[m] && ob[o - 1] == nb[m];
    if (match) {
      --o;
      fs[k] = fs[o];
      fn[k] = fn[o];
      flags[k] = flags[o];
      move_row(k, o);
    } else {
      fs[k] = 0.0;
      fn[k] = 0.0;
      flags[k] = 0;
      clear_row(k);
    }
    oa[k] = na[m];
    ob[k] = nb[m];
    --n;
  }
  // (the old entries left, o of them, all before every new pair, are in place: k == o)
  list.resize_outputs(total);
}
}  // namespace

void ContactList::set_ext_stride(int32_t stride) {
  if (stride == ext_stride) return;
  const size_t n = size(), old = static_cast<size_t>(ext_stride), now = static_cast<size_t>(stride);
  std::vector<double> rows(n * now, 0.0);
  for (size_t k = 0; k < n; ++k)
    std::copy_n(ext.data() + k * old, std::min(old, now), rows.data() + k * now);
  ext.swap(rows);
  moment.resize(stride > 0 ? n : 0, 0.0);
  ext_stride = stride;
}

void merge_pairs(ContactList& list, const std::vector<int32_t>& ni,
                 const std::vector<int32_t>& nj) {
  merge_impl(list, &ContactList::i, &ContactList::j, ni, nj);
}

void merge_pairs(WallContactList& list, const std::vector<int32_t>& np,
                 const std::vector<int32_t>& nw) {
  merge_impl(list, &WallContactList::p, &WallContactList::w, np, nw);
}

}  // namespace claydem::contact
