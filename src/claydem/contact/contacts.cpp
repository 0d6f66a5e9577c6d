#include "claydem/contact/contacts.h"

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
  // Contacts are visited in (i, j) order, so each j's list comes out sorted by i.
  std::vector<int32_t>& fill = scratch_fill_;
  fill.assign(jstart.begin(), jstart.end() - 1);
  for (size_t c = 0; c < nc; ++c) jlist[fill[j[c]]++] = static_cast<int32_t>(c);
}

void WallContactList::index(size_t n_particles) {
  start.assign(n_particles + 1, 0);
  for (size_t c = 0; c < size(); ++c) ++start[p[c] + 1];
  for (size_t k = 0; k < n_particles; ++k) start[k + 1] += start[k];
}

namespace {
// Generic merge-join of two (a, b)-sorted pair lists.
template <class List>
void merge_impl(List& list, std::vector<int32_t> List::*A, std::vector<int32_t> List::*B,
                const std::vector<int32_t>& na, const std::vector<int32_t>& nb,
                List& out) {
  const auto& oa = list.*A;
  const auto& ob = list.*B;
  const size_t no = oa.size(), nn = na.size();
  auto less = [](int32_t a1, int32_t b1, int32_t a2, int32_t b2) {
    return a1 < a2 || (a1 == a2 && b1 < b2);
  };
  // First pass: the exact size (new pairs + old bonded pairs absent from the new list),
  // so that the arrays hold no spare capacity.
  size_t total = nn;
  for (size_t o = 0, n = 0; o < no;) {
    if (n < nn && less(na[n], nb[n], oa[o], ob[o])) {
      ++n;
    } else {
      if (!(n < nn && oa[o] == na[n] && ob[o] == nb[n]) && (list.flags[o] & kBonded)) ++total;
      ++o;
    }
  }
  out.resize_history(total);
  size_t o = 0, n = 0, k = 0;
  auto copy_old = [&](size_t from, size_t to) {
    out.fs[to] = list.fs[from];
    out.fn[to] = list.fn[from];
    out.flags[to] = list.flags[from];
  };
  while (n < nn || o < no) {
    const bool have_new = n < nn, have_old = o < no;
    if (have_old && (!have_new || less(oa[o], ob[o], na[n], nb[n]))) {
      // old pair not in the new list: keep it only if it is bonded
      if (list.flags[o] & kBonded) {
        (out.*A)[k] = oa[o];
        (out.*B)[k] = ob[o];
        copy_old(o, k);
        ++k;
      }
      ++o;
    } else {
      (out.*A)[k] = na[n];
      (out.*B)[k] = nb[n];
      if (have_old && oa[o] == na[n] && ob[o] == nb[n]) {
        copy_old(o, k);
        ++o;
      } else {
        out.fs[k] = 0.0;
        out.fn[k] = 0.0;
        out.flags[k] = 0;
      }
      ++k;
      ++n;
    }
  }
  list.swap_history(out);
  list.resize_outputs(total);
}
}  // namespace

void merge_pairs(ContactList& list, const std::vector<int32_t>& ni,
                 const std::vector<int32_t>& nj, ContactList& scratch) {
  merge_impl(list, &ContactList::i, &ContactList::j, ni, nj, scratch);
}

void merge_pairs(WallContactList& list, const std::vector<int32_t>& np,
                 const std::vector<int32_t>& nw, WallContactList& scratch) {
  merge_impl(list, &WallContactList::p, &WallContactList::w, np, nw, scratch);
}

}  // namespace claydem::contact
