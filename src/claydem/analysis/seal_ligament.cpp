#include "claydem/analysis/seal_ligament.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>

namespace claydem::analysis {

double LigamentStretch::length() const {
  return std::hypot(x1 - x0, y1 - y0);
}

namespace {

// The network's connected parts over the pieces that conduct (T >= t_min).
struct ConductingParts {
  std::vector<int> part;  // each point's part (-1: not on a conducting piece)
  int count = 0;
  double tmax = 0.0;  // the largest transmissivity of a conducting piece
};

// The parts of the network joined by the pieces of transmissivity t_min or more.
ConductingParts conducting_parts(const std::vector<NetworkPoint>& pts,
                                 const std::vector<NetworkPiece>& pcs, double t_min) {
  ConductingParts out;
  std::vector<int> root(pts.size());
  for (size_t p = 0; p < pts.size(); ++p) root[p] = static_cast<int>(p);
  auto find = [&](int p) {
    while (root[p] != p) p = root[p] = root[root[p]];
    return p;
  };
  std::vector<char> used(pts.size(), 0);
  double tmax = 0.0;
  for (const NetworkPiece& pc : pcs) {
    if (pc.T < t_min) continue;
    const int a = find(pc.a), b = find(pc.b);
    if (a != b) root[std::max(a, b)] = std::min(a, b);
    used[pc.a] = used[pc.b] = 1;
    tmax = std::max(tmax, pc.T);
  }
  out.tmax = tmax;
  if (!(tmax > 0.0)) return out;
  std::vector<int> part(pts.size(), -1);
  int C = 0;
  for (size_t p = 0; p < pts.size(); ++p) {
    if (!used[p]) continue;
    const int r = find(static_cast<int>(p));
    if (part[r] < 0) part[r] = C++;
    part[p] = part[r];
  }
  out.part = std::move(part);
  out.count = C;
  return out;
}

// The least intact clay from the top face to the bottom face over the parts: its length
// and its stretches top-down.
struct LigamentPath {
  double length = 0.0;
  std::vector<LigamentStretch> stretches;
};

// Dijkstra from the top face over the parts, then the bottom face: a part's distance is the
// least intact clay from the top face to it; stretches between two parts are looked for up
// to `search` apart (points in bins of that size).
LigamentPath shortest_ligament(const std::vector<NetworkPoint>& pts, const ConductingParts& parts,
                               const FlowGrid& g, double search) {
  const std::vector<int>& part = parts.part;
  const int C = parts.count;
  const double H = g.y1 - g.y0;
  const int nbx = std::max(1, static_cast<int>(std::ceil((g.x1 - g.x0) / search)));
  const int nby = std::max(1, static_cast<int>(std::ceil(H / search)));
  auto bin_of = [&](double x, double y, int& bi, int& bj) {
    bi = std::clamp(static_cast<int>(std::floor((x - g.x0) / search)), 0, nbx - 1);
    bj = std::clamp(static_cast<int>(std::floor((y - g.y0) / search)), 0, nby - 1);
  };
  std::vector<std::vector<int32_t>> bins(static_cast<size_t>(nbx) * nby), members(C);
  for (size_t p = 0; p < pts.size(); ++p) {
    if (part[p] < 0) continue;
    int bi, bj;
    bin_of(pts[p].x, pts[p].y, bi, bj);
    bins[static_cast<size_t>(bj) * nbx + bi].push_back(static_cast<int32_t>(p));
    members[part[p]].push_back(static_cast<int32_t>(p));
  }
  const double inf = std::numeric_limits<double>::infinity();
  const int BOT = C;  // node C: the bottom face
  std::vector<double> dist(C + 1, inf);
  std::vector<int> prev(C + 1, -1);  // -1: from the top face
  std::vector<LigamentStretch> how(C + 1);
  auto relax = [&](int v, double d, int from, LigamentStretch s) {
    if (d >= dist[v]) return false;
    dist[v] = d;
    prev[v] = from;
    how[v] = s;
    return true;
  };
  const double cx = 0.5 * (g.x0 + g.x1);
  relax(BOT, H, -1, {cx, g.y1, cx, g.y0});
  for (size_t p = 0; p < pts.size(); ++p) {
    if (part[p] < 0) continue;
    const NetworkPoint& P = pts[p];
    relax(part[p], P.face == PointFace::kTop ? 0.0 : g.y1 - P.y, -1, {P.x, g.y1, P.x, P.y});
  }
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> queue;
  for (int v = 0; v <= C; ++v)
    if (dist[v] < inf) queue.push({dist[v], v});
  std::vector<char> done(C + 1, 0);
  while (!queue.empty()) {
    const auto [du, u] = queue.top();
    queue.pop();
    if (done[u] || du > dist[u]) continue;
    done[u] = 1;
    if (u == BOT) break;
    for (int32_t p : members[u]) {
      const NetworkPoint& P = pts[p];
      if (relax(BOT, du + (P.face == PointFace::kBottom ? 0.0 : P.y - g.y0), u,
                {P.x, P.y, P.x, g.y0}))
        queue.push({dist[BOT], BOT});
      int bi, bj;
      bin_of(P.x, P.y, bi, bj);
      for (int j = std::max(0, bj - 1); j <= std::min(nby - 1, bj + 1); ++j)
        for (int i = std::max(0, bi - 1); i <= std::min(nbx - 1, bi + 1); ++i)
          for (int32_t q : bins[static_cast<size_t>(j) * nbx + i]) {
            const int v = part[q];
            if (v == u || done[v]) continue;
            const NetworkPoint& Q = pts[q];
            const double d = std::hypot(P.x - Q.x, P.y - Q.y);
            if (d > search) continue;
            if (relax(v, du + d, u, {P.x, P.y, Q.x, Q.y})) queue.push({dist[v], v});
          }
    }
  }
  LigamentPath out;
  out.length = dist[BOT];
  for (int v = BOT; v >= 0; v = prev[v]) {
    if (how[v].length() > 0.0) out.stretches.push_back(how[v]);
    if (prev[v] < 0) break;
  }
  std::reverse(out.stretches.begin(), out.stretches.end());
  return out;
}

// The flow's k_eq with every stretch cracked, each a little longer than itself so that its
// ends join the network.
double k_eq_with_ligament_cracked(const SealLigament& lig, const FlowGrid& g, double k_clay,
                                  const std::vector<CrackSegment>& cracks, const FlowOptions& o) {
  const double dx = (g.x1 - g.x0) / g.nx, dy = (g.y1 - g.y0) / g.ny;
  const double join = o.join_tolerance_m >= 0.0 ? o.join_tolerance_m : 0.25 * std::min(dx, dy);
  std::vector<CrackSegment> more = cracks;
  for (const LigamentStretch& s : lig.stretches) {
    const double L = s.length();
    more.push_back({0.5 * (s.x0 + s.x1), 0.5 * (s.y0 + s.y1), (s.x1 - s.x0) / L, (s.y1 - s.y0) / L,
                    L + 0.5 * join, lig.aperture_m});
  }
  return solve_barrier_flow(g, k_clay, more, o).k_eq;
}

}  // namespace

SealLigament seal_ligament(const FlowResult& flow, const FlowGrid& g, double k_clay,
                           const std::vector<CrackSegment>& cracks, const FlowOptions& o,
                           bool without, double search_m) {
  SealLigament out;
  const auto& pts = flow.network.points;
  const auto& pcs = flow.network.pieces;
  const double H = g.y1 - g.y0;
  out.length_m = H;
  if (pcs.empty()) return out;
  // a piece that carries less than a cell's width of clay (T < k_clay min(dx, dy)) is no
  // path for the water: it is not part of the network here
  const double t_min = k_clay * std::min((g.x1 - g.x0) / g.nx, H / g.ny);
  const ConductingParts parts = conducting_parts(pts, pcs, t_min);
  const double tmax = parts.tmax;
  if (!(tmax > 0.0)) return out;
  out.aperture_m =
      std::cbrt(tmax * 12.0 * kWaterViscosity_Pa_s / (kWaterDensity_kg_per_m3 * kGravity_m_per_s2));
  const double search = search_m > 0.0 ? search_m : std::hypot(g.x1 - g.x0, H);
  LigamentPath path = shortest_ligament(pts, parts, g, search);
  out.length_m = path.length;
  out.cracked_through = path.length == 0.0;
  out.stretches = std::move(path.stretches);
  if (!without) return out;
  if (out.cracked_through || out.stretches.empty()) {
    out.k_eq_without = flow.k_eq;
    return out;
  }
  out.k_eq_without = k_eq_with_ligament_cracked(out, g, k_clay, cracks, o);
  return out;
}

}  // namespace claydem::analysis
