#include "mesh_cells.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "isocloud/runtime/plotting_rules.h"

namespace isocloud::runtime::mesh {

namespace {

using Vec = std::array<double, 3>;

double dot(const Vec& a, const Vec& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
double length(const Vec& a) { return std::sqrt(dot(a, a)); }

// A vertex's merge and projection are judged against the slope of f at the
// node's edge roots (their mean |grad f|), and the node's largest side.
// Sheets merge where their combined vertex is within about a twentieth of a
// node of where grad f vanishes on f = 0: f = g k crossing at a line has
// |grad f| growing as the distance from the line, which at the roots (half
// a node away) is the reference slope.
constexpr double merge_slope = 0.25, merge_value = 0.05;
// A vertex is singular (no normal) where |grad f| is below this share of the roots' slope.
constexpr double singular_slope = 0.1;
constexpr int projection_steps = 2;

// Union-find over the twelve edges.
struct EdgeSets {
  std::array<std::int8_t, 12> parent;
  EdgeSets() { std::iota(parent.begin(), parent.end(), std::int8_t{0}); }
  int find(int e) {
    while (parent[static_cast<std::size_t>(e)] != e) e = parent[static_cast<std::size_t>(e)] = parent[static_cast<std::size_t>(parent[static_cast<std::size_t>(e)])];
    return e;
  }
  void join(int a, int b) { parent[static_cast<std::size_t>(find(a))] = static_cast<std::int8_t>(find(b)); }
};

// The edge between two corners that differ in one bit.
int edge_between(int p, int q) {
  const int bit = p ^ q;
  const int axis = bit == 1 ? 0 : bit == 2 ? 1 : 2;
  return edge_index(axis, std::min(p, q));
}

// Marching cubes' rule on one face: its roots pair up around the corners
// they cut off; with four roots, the bilinear interpolant's saddle decides
// which diagonal is joined (the asymptotic decider). The rule reads only
// the face's four values in a fixed order, so the two nodes sharing the
// face pair its roots alike, and the mesh has no cracks.
void pair_face(const std::array<double, 8>& corner, int axis, int side, EdgeSets& sets) {
  const int b = (axis + 1) % 3, c = (axis + 2) % 3;
  const int base = side << axis;
  const std::array<int, 4> q = {base, base | (1 << b), base | (1 << b) | (1 << c), base | (1 << c)};
  std::array<int, 4> edge{};
  int roots = 0;
  for (int i = 0; i < 4; ++i) {
    edge[static_cast<std::size_t>(i)] = edge_between(q[static_cast<std::size_t>(i)], q[static_cast<std::size_t>((i + 1) % 4)]);
    roots += sign_change(corner[static_cast<std::size_t>(q[static_cast<std::size_t>(i)])],
                         corner[static_cast<std::size_t>(q[static_cast<std::size_t>((i + 1) % 4)])]);
  }
  // edge[i] joins q[i] and q[i + 1]; the edges about corner q[i] are edge[i - 1] and edge[i].
  const auto cut = [&](int i) { sets.join(edge[static_cast<std::size_t>((i + 3) % 4)], edge[static_cast<std::size_t>(i)]); };
  if (roots == 2) {
    std::array<int, 2> found{};
    int n = 0;
    for (int i = 0; i < 4; ++i)
      if (sign_change(corner[static_cast<std::size_t>(q[static_cast<std::size_t>(i)])], corner[static_cast<std::size_t>(q[static_cast<std::size_t>((i + 1) % 4)])]))
        found[static_cast<std::size_t>(n++)] = edge[static_cast<std::size_t>(i)];
    sets.join(found[0], found[1]);
  } else if (roots == 4) {
    const double v0 = corner[static_cast<std::size_t>(q[0])], v1 = corner[static_cast<std::size_t>(q[1])];
    const double v2 = corner[static_cast<std::size_t>(q[2])], v3 = corner[static_cast<std::size_t>(q[3])];
    const double saddle = (v0 * v2 - v1 * v3) / (v0 + v2 - v1 - v3);
    const bool joined02 = std::isfinite(saddle) && negative(saddle) == negative(v0);
    if (joined02) cut(1), cut(3);
    else cut(0), cut(2);
  }
}

// Groups the sign-change edges into sheets; returns how many.
int group_sheets(NodeSheets& node) {
  EdgeSets sets;
  for (int axis = 0; axis < 3; ++axis)
    for (int side = 0; side < 2; ++side) pair_face(node.corner, axis, side, sets);
  std::array<std::int8_t, 12> label;
  label.fill(-1);
  int sheets = 0;
  node.sheet_of_edge.fill(-1);
  for (int e = 0; e < 12; ++e) {
    const int lower = edge_lower_corner(e), upper = lower | (1 << (e / 4));
    if (!sign_change(node.corner[static_cast<std::size_t>(lower)], node.corner[static_cast<std::size_t>(upper)])) continue;
    std::int8_t& l = label[static_cast<std::size_t>(sets.find(e))];
    // More than four sheets cannot arise from the face rule; merge any excess into the last.
    if (l < 0) l = static_cast<std::int8_t>(std::min(sheets++, 3));
    node.sheet_of_edge[static_cast<std::size_t>(e)] = l;
  }
  return std::min(sheets, 4);
}

// Eigen-decomposition of a symmetric 3x3 matrix by Jacobi rotations.
void symmetric_eigen(std::array<std::array<double, 3>, 3> a, Vec& values, std::array<Vec, 3>& vectors) {
  std::array<std::array<double, 3>, 3> v = {{{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}};
  for (int sweep = 0; sweep < 12; ++sweep) {
    const double off = a[0][1] * a[0][1] + a[0][2] * a[0][2] + a[1][2] * a[1][2];
    if (!(off > 1e-30 * (a[0][0] * a[0][0] + a[1][1] * a[1][1] + a[2][2] * a[2][2]))) break;
    for (std::size_t p = 0; p < 2; ++p)
      for (std::size_t q = p + 1; q < 3; ++q) {
        if (a[p][q] == 0) continue;
        const double theta = (a[q][q] - a[p][p]) / (2 * a[p][q]);
        const double t = (theta >= 0 ? 1 : -1) / (std::fabs(theta) + std::sqrt(theta * theta + 1));
        const double cs = 1 / std::sqrt(t * t + 1), sn = t * cs;
        for (std::size_t k = 0; k < 3; ++k) {
          const double akp = a[k][p], akq = a[k][q];
          a[k][p] = cs * akp - sn * akq, a[k][q] = sn * akp + cs * akq;
        }
        for (std::size_t k = 0; k < 3; ++k) {
          const double apk = a[p][k], aqk = a[q][k];
          a[p][k] = cs * apk - sn * aqk, a[q][k] = sn * apk + cs * aqk;
        }
        for (std::size_t k = 0; k < 3; ++k) {
          const double vkp = v[k][p], vkq = v[k][q];
          v[k][p] = cs * vkp - sn * vkq, v[k][q] = sn * vkp + cs * vkq;
        }
      }
  }
  for (std::size_t i = 0; i < 3; ++i) {
    values[i] = a[i][i];
    vectors[i] = {v[0][i], v[1][i], v[2][i]};
  }
}

// Moves x along d to the point of the line x + t d in [lo, hi] nearest x,
// if the line meets the box.
void slide_into(Vec& x, const Vec& d, const Vec& lo, const Vec& hi) {
  double from = -INFINITY, to = INFINITY;
  for (std::size_t i = 0; i < 3; ++i) {
    if (d[i] == 0) {
      if (!(x[i] >= lo[i] && x[i] <= hi[i])) return;
      continue;
    }
    const double a = (lo[i] - x[i]) / d[i], b = (hi[i] - x[i]) / d[i];
    from = std::max(from, std::min(a, b)), to = std::min(to, std::max(a, b));
  }
  if (!(from <= to)) return;
  const double t = std::clamp(0.0, from, to);
  for (std::size_t i = 0; i < 3; ++i) x[i] += t * d[i];
}

// Dual contouring's quadratic error function: the sum of squared distances
// to the tangent planes at the roots. Its minimum nearest the roots' mean
// (directions whose eigenvalue is under a tenth of the largest left at the
// mean) lies on a crease or corner where planes of different directions
// meet, and on the tangent plane where they agree.
struct QuadraticError {
  std::array<std::array<double, 3>, 3> a{};
  Vec b{}, sum{};
  int points = 0;

  void add(const Vec& p, const Vec& n) {
    const double d = dot(n, p);
    for (std::size_t i = 0; i < 3; ++i) {
      for (std::size_t j = 0; j < 3; ++j) a[i][j] += n[i] * n[j];
      b[i] += n[i] * d;
      sum[i] += p[i];
    }
    ++points;
  }
  // The sheets' errors with equal weight, each over its roots: a sheet cut
  // at one edge counts as much as one cut at five.
  static QuadraticError of_sheets(std::span<const QuadraticError> sheets) {
    QuadraticError all;
    for (const QuadraticError& s : sheets) {
      const double w = 1.0 / s.points;
      for (std::size_t i = 0; i < 3; ++i) {
        for (std::size_t j = 0; j < 3; ++j) all.a[i][j] += w * s.a[i][j];
        all.b[i] += w * s.b[i];
        all.sum[i] += w * s.sum[i];
      }
    }
    all.points = static_cast<int>(sheets.size());
    return all;
  }
  void add_mass(const Vec& p) {
    for (std::size_t i = 0; i < 3; ++i) sum[i] += p[i];
    ++points;
  }
  // Outside the node [lo, hi], the minimum is another node's feature: a
  // sheet's vertex is then the roots' mean, inside, which the projection
  // moves onto the surface; where sheets may cross, it is clamped into the
  // node, nearest the crossing the node holds if any.
  Vec minimum(const Vec& lo, const Vec& hi, bool clamp) const {
    Vec mass{sum[0] / points, sum[1] / points, sum[2] / points};
    Vec values;
    std::array<Vec, 3> vectors;
    symmetric_eigen(a, values, vectors);
    const double largest = std::max({values[0], values[1], values[2]});
    Vec residual{b[0], b[1], b[2]};  // b - A mass
    for (std::size_t i = 0; i < 3; ++i) residual[i] -= dot(a[i], mass);
    Vec x = mass;
    int free_directions = 0;
    std::size_t free = 0;
    for (std::size_t k = 0; k < 3; ++k) {
      if (!(values[k] > 0.1 * largest)) {
        ++free_directions, free = k;
        continue;
      }
      const double along = dot(vectors[k], residual) / values[k];
      for (std::size_t i = 0; i < 3; ++i) x[i] += along * vectors[k][i];
    }
    // On a crease (one free direction), slide along it into the node where
    // the crease passes through it, rather than clamping off it.
    if (clamp && free_directions == 1) slide_into(x, vectors[free], lo, hi);
    for (std::size_t i = 0; i < 3; ++i) {
      if (!std::isfinite(x[i])) return mass;
      if (!(x[i] >= lo[i] && x[i] <= hi[i]) && !clamp) return mass;
      x[i] = std::clamp(x[i], lo[i], hi[i]);
    }
    return x;
  }
};

// Gradient evaluations at many points, in one batch.
struct Probe {
  std::array<std::vector<double>, 3> at;
  std::array<std::vector<double>, 4> out;  // f, then the gradient
  void push(const Vec& p) {
    for (std::size_t k = 0; k < 3; ++k) at[k].push_back(p[k]);
  }
  void run(const SurfaceFunctions& f) {
    const std::size_t n = at[0].size();
    for (auto& o : out) o.resize(n);
    if (n > 0) f.gradient_batch(n, at[0].data(), at[1].data(), at[2].data(), out[0].data(), out[1].data(), out[2].data(), out[3].data());
  }
  Vec gradient(std::size_t i) const { return {out[1][i], out[2][i], out[3][i]}; }
  void clear() {
    for (auto& v : at) v.clear();
  }
};

struct NodeFrame {
  Vec lo, hi;
  double slope = 0;  // mean |grad f| at the roots
  double h = 0;
};

NodeFrame frame_of(const Lattice& lattice, const Cell& cell) {
  NodeFrame frame;
  frame.lo = lattice.corner(cell, 0);
  frame.hi = lattice.corner(cell, 7);
  frame.h = std::max({frame.hi[0] - frame.lo[0], frame.hi[1] - frame.lo[1], frame.hi[2] - frame.lo[2]});
  return frame;
}

bool within_reach(const NodeFrame& frame, const Vec& p) {
  for (std::size_t i = 0; i < 3; ++i) {
    const double margin = 0.5 * (frame.hi[i] - frame.lo[i]);
    if (!(p[i] >= frame.lo[i] - margin && p[i] <= frame.hi[i] + margin)) return false;
  }
  return true;
}

// The roots of the nodes' sign-change edges, with the gradient there.
struct Roots {
  Probe probe;
  std::vector<std::size_t> first;  // per node: its first root
  std::vector<std::uint8_t> edge;  // per root
};

// Each root by linear interpolation of the corner values, then one step of
// false position on the part of the edge where f changes sign, with f from
// the first gradient batch: a root of a curved f (or of a product, where
// sheets cross) moves onto the surface, and the tangent planes the vertices
// come from with it.
Roots edge_roots(const SurfaceFunctions& f, const Lattice& lattice, std::vector<NodeSheets>& nodes) {
  Roots roots;
  struct Edge {
    Vec a, b;
    double fa, fb, t;
  };
  std::vector<Edge> edges;
  for (NodeSheets& node : nodes) {
    roots.first.push_back(roots.edge.size());
    for (int e = 0; e < 12; ++e) {
      if (node.sheet_of_edge[static_cast<std::size_t>(e)] < 0) continue;
      const int lower = edge_lower_corner(e), upper = lower | (1 << (e / 4));
      Edge edge{lattice.corner(node.cell, lower), lattice.corner(node.cell, upper), node.corner[static_cast<std::size_t>(lower)],
                node.corner[static_cast<std::size_t>(upper)], 0};
      edge.t = edge.fa / (edge.fa - edge.fb);
      edges.push_back(edge);
      roots.edge.push_back(static_cast<std::uint8_t>(e));
    }
  }
  roots.first.push_back(roots.edge.size());
  const auto at = [](const Edge& e, double t) { return Vec{e.a[0] + t * (e.b[0] - e.a[0]), e.a[1] + t * (e.b[1] - e.a[1]), e.a[2] + t * (e.b[2] - e.a[2])}; };
  for (const Edge& e : edges) roots.probe.push(at(e, e.t));
  roots.probe.run(f);
  roots.probe.clear();
  for (std::size_t r = 0; r < edges.size(); ++r) {
    const Edge& e = edges[r];
    const double ft = roots.probe.out[0][r];
    double t = e.t;
    if (std::isfinite(ft) && ft != 0) {
      const bool low_side = negative(ft) != negative(e.fa);  // the sign changes between a and the root
      const double t0 = low_side ? 0 : e.t, t1 = low_side ? e.t : 1, f0 = low_side ? e.fa : ft, f1 = low_side ? ft : e.fb;
      const double next = t0 + (t1 - t0) * f0 / (f0 - f1);
      if (std::isfinite(next)) t = std::clamp(next, 0.0, 1.0);
    }
    roots.probe.push(at(e, t));
  }
  roots.probe.run(f);
  return roots;
}

// Each sheet's vertex at its error function's minimum; for a node of
// several sheets, also the minimum of all its roots together, returned.
std::vector<Vec> place_vertices(const Roots& roots, std::vector<NodeSheets>& nodes, std::vector<NodeFrame>& frames) {
  std::vector<Vec> combined(nodes.size());
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    NodeSheets& node = nodes[i];
    std::array<QuadraticError, 4> sheet{};
    double slope = 0;
    for (std::size_t r = roots.first[i]; r < roots.first[i + 1]; ++r) {
      const Vec p = {roots.probe.at[0][r], roots.probe.at[1][r], roots.probe.at[2][r]};
      const Vec g = roots.probe.gradient(r);
      const double len = length(g);
      QuadraticError& q = sheet[static_cast<std::size_t>(node.sheet_of_edge[roots.edge[r]])];
      if (std::isfinite(len) && len > 0) {
        const Vec n = {g[0] / len, g[1] / len, g[2] / len};
        q.add(p, n);
        slope += len;
      } else {
        q.add_mass(p);
      }
    }
    frames[i].slope = slope / static_cast<double>(roots.first[i + 1] - roots.first[i]);
    for (int s = 0; s < node.sheets; ++s) node.vertex[static_cast<std::size_t>(s)] = sheet[static_cast<std::size_t>(s)].minimum(frames[i].lo, frames[i].hi, false);
    combined[i] = node.sheets > 1 ? QuadraticError::of_sheets(std::span(sheet).first(static_cast<std::size_t>(node.sheets))).minimum(frames[i].lo, frames[i].hi, true)
                                  : node.vertex[0];
  }
  return combined;
}

// Sheets that cross inside their node become one vertex where they cross:
// there f and grad f nearly vanish at the minimum of all the roots' error.
void merge_crossing_sheets(const SurfaceFunctions& f, const std::vector<Vec>& combined, std::vector<NodeSheets>& nodes,
                           const std::vector<NodeFrame>& frames) {
  Probe probe;
  std::vector<std::size_t> asked;
  for (std::size_t i = 0; i < nodes.size(); ++i)
    if (nodes[i].sheets > 1) probe.push(combined[i]), asked.push_back(i);
  probe.run(f);
  for (std::size_t k = 0; k < asked.size(); ++k) {
    NodeSheets& node = nodes[asked[k]];
    const NodeFrame& frame = frames[asked[k]];
    const double value = std::fabs(probe.out[0][k]), slope = length(probe.gradient(k));
    if (!(slope <= merge_slope * frame.slope && value <= merge_value * frame.h * frame.slope)) continue;
    node.sheets = 1;
    for (std::int8_t& s : node.sheet_of_edge) s = s < 0 ? s : 0;
    node.vertex[0] = combined[asked[k]];
    node.flags[0] = OnSingularity;
  }
}

// Newton steps from each vertex onto f = 0 along the gradient, kept only
// while they stay within half a node of it (the nearest point of the sheet
// may lie just across a face); then the normals. A vertex where |grad f|
// all but vanishes stays where its error function put it (a crease, an
// apex), and is singular.
void project_vertices(const SurfaceFunctions& f, std::vector<NodeSheets>& nodes, const std::vector<NodeFrame>& frames) {
  Probe probe;
  for (int step = 0; step <= projection_steps; ++step) {
    probe.clear();
    for (const NodeSheets& node : nodes)
      for (int s = 0; s < node.sheets; ++s) probe.push(node.vertex[static_cast<std::size_t>(s)]);
    probe.run(f);
    std::size_t k = 0;
    for (std::size_t i = 0; i < nodes.size(); ++i) {
      NodeSheets& node = nodes[i];
      for (int s = 0; s < node.sheets; ++s, ++k) {
        const auto si = static_cast<std::size_t>(s);
        const Vec g = probe.gradient(k);
        const double len = length(g), value = probe.out[0][k];
        const bool singular = (node.flags[si] & OnSingularity) != 0 || !(len >= singular_slope * frames[i].slope) || !std::isfinite(value);
        if (step == projection_steps || singular) {
          node.flags[si] = singular ? OnSingularity : 0;
          for (std::size_t a = 0; a < 3; ++a) node.normal[si][a] = singular ? 0.0F : static_cast<float>(g[a] / len);
          continue;
        }
        Vec next = node.vertex[si];
        for (std::size_t a = 0; a < 3; ++a) next[a] -= value * g[a] / (len * len);
        if (within_reach(frames[i], next)) node.vertex[si] = next;
      }
    }
  }
}

// Sheets of a node whose vertices coincide (a pinch, where sheets meet at
// a point the face rule keeps apart) become one singular vertex, so that
// no two vertices of the mesh share a position.
void merge_coincident_sheets(NodeSheets& node, double h) {
  for (int s = node.sheets - 1; s > 0; --s)
    for (int t = 0; t < s; ++t) {
      const auto si = static_cast<std::size_t>(s), ti = static_cast<std::size_t>(t);
      const Vec d = {node.vertex[si][0] - node.vertex[ti][0], node.vertex[si][1] - node.vertex[ti][1], node.vertex[si][2] - node.vertex[ti][2]};
      if (!(length(d) <= 1e-3 * h)) continue;
      node.flags[ti] = OnSingularity;
      node.normal[ti] = {0, 0, 0};
      for (std::int8_t& e : node.sheet_of_edge) e = e == s ? static_cast<std::int8_t>(t) : e > s ? static_cast<std::int8_t>(e - 1) : e;
      for (int u = s; u + 1 < node.sheets; ++u) {
        const auto ui = static_cast<std::size_t>(u);
        node.vertex[ui] = node.vertex[ui + 1], node.normal[ui] = node.normal[ui + 1], node.flags[ui] = node.flags[ui + 1];
      }
      --node.sheets;
      break;
    }
}

}  // namespace

double Lattice::coordinate(std::size_t axis, std::int64_t i) const {
  return rules::lattice_coordinate(box.lo[axis], box.hi[axis], i, depth);
}

std::array<double, 3> Lattice::corner(const Cell& cell, int k) const {
  return {coordinate(0, cell[0] + (k & 1)), coordinate(1, cell[1] + ((k >> 1) & 1)), coordinate(2, cell[2] + ((k >> 2) & 1))};
}

std::array<double, 3> Lattice::side() const {
  return {coordinate(0, 1) - coordinate(0, 0), coordinate(1, 1) - coordinate(1, 0), coordinate(2, 1) - coordinate(2, 0)};
}

Cell Lattice::cell_of(const std::array<double, 3>& p) const {
  const std::array<double, 3> h = side();
  Cell cell;
  for (std::size_t a = 0; a < 3; ++a)
    cell[a] = std::clamp(static_cast<std::int64_t>(std::floor((p[a] - box.lo[a]) / h[a])), std::int64_t{0}, cells() - 1);
  return cell;
}

std::vector<std::array<double, 8>> corner_values(const SurfaceFunctions& f, const Lattice& lattice, std::span<const Cell> cells) {
  std::array<std::vector<double>, 3> at;
  for (auto& v : at) v.reserve(8 * cells.size());
  for (const Cell& cell : cells)
    for (int k = 0; k < 8; ++k) {
      const Vec p = lattice.corner(cell, k);
      for (std::size_t a = 0; a < 3; ++a) at[a].push_back(p[a]);
    }
  std::vector<double> out(at[0].size());
  if (!out.empty()) f.batch(out.size(), at[0].data(), at[1].data(), at[2].data(), out.data());
  std::vector<std::array<double, 8>> corners(cells.size());
  for (std::size_t i = 0; i < cells.size(); ++i) std::copy_n(out.begin() + static_cast<std::ptrdiff_t>(8 * i), 8, corners[i].begin());
  return corners;
}

bool has_sign_change(const std::array<double, 8>& corner) {
  for (int e = 0; e < 12; ++e) {
    const int lower = edge_lower_corner(e);
    if (sign_change(corner[static_cast<std::size_t>(lower)], corner[static_cast<std::size_t>(lower | (1 << (e / 4)))])) return true;
  }
  return false;
}

std::vector<NodeSheets> analyse_nodes(const SurfaceFunctions& f, const Lattice& lattice, std::span<const Cell> cells,
                                      std::span<const std::array<double, 8>> corners) {
  std::vector<NodeSheets> nodes(cells.size());
  std::vector<NodeFrame> frames(cells.size());
  for (std::size_t i = 0; i < cells.size(); ++i) {
    nodes[i].cell = cells[i];
    nodes[i].corner = corners[i];
    nodes[i].sheets = group_sheets(nodes[i]);
    nodes[i].flags.fill(0);
    frames[i] = frame_of(lattice, cells[i]);
  }
  const Roots roots = edge_roots(f, lattice, nodes);
  const std::vector<Vec> combined = place_vertices(roots, nodes, frames);
  merge_crossing_sheets(f, combined, nodes, frames);
  project_vertices(f, nodes, frames);
  for (std::size_t i = 0; i < nodes.size(); ++i) merge_coincident_sheets(nodes[i], frames[i].h);
  return nodes;
}

}  // namespace isocloud::runtime::mesh
