#include "mesh_cells.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "isocloud/runtime/plotting_rules.h"
#include "quadratic_error.h"
#include "union_find.h"

namespace isocloud::runtime::mesh {

namespace {

using Vec = std::array<double, 3>;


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
constexpr double root_floor = 1e-3, root_nudge = 0.01;
constexpr double crease_cosine = 0.7;
// The walk to a crossing: its steps, and the difference step of its Hessian in node sides.
constexpr int crossing_steps = 6;
constexpr double crossing_damping = 0.01;
constexpr double difference_step = 1.0 / 64;

// Union-find over the twelve edges.
using EdgeSets = UnionFind<std::array<std::int8_t, 12>>;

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
  EdgeSets sets({});
  for (int axis = 0; axis < 3; ++axis)
    for (int side = 0; side < 2; ++side) pair_face(node.corner, axis, side, sets);
  std::array<std::int8_t, 12> label;
  label.fill(-1);
  int sheets = 0;
  node.sheet_of_edge.fill(-1);
  for (int e = 0; e < 12; ++e) {
    const int lower = edge_lower_corner(e), upper = lower | (1 << (e / 4));
    if (!sign_change(node.corner[static_cast<std::size_t>(lower)], node.corner[static_cast<std::size_t>(upper)])) continue;
    std::int8_t& l = label[sets.find(static_cast<std::size_t>(e))];
    // More than four sheets cannot arise from the face rule; merge any excess into the last.
    if (l < 0) l = static_cast<std::int8_t>(std::min(sheets++, 3));
    node.sheet_of_edge[static_cast<std::size_t>(e)] = l;
  }
  return std::min(sheets, 4);
}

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
  // Per sheet, its root nearest the surface to first order (|f| / |grad f|):
  // the vertex where the projection does not come nearer.
  std::array<Vec, 4> root{}, root_gradient{};
  std::array<double, 4> root_distance{INFINITY, INFINITY, INFINITY, INFINITY};
  // Whether the roots' normals turn by more than 45 degrees: sheets may
  // cross (or a cone's apex lie) in the node even where the face rule
  // joined them into one sheet.
  bool creased = false;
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
Roots edge_roots(const SurfaceFunctions& f, const Lattice& lattice, std::span<NodeSheets> nodes) {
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
std::vector<Vec> place_vertices(const Roots& roots, std::span<NodeSheets> nodes, std::vector<NodeFrame>& frames) {
  std::vector<Vec> combined(nodes.size());
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    NodeSheets& node = nodes[i];
    std::array<QuadraticError, 4> sheet{};
    double slope = 0;
    Vec first_normal{0, 0, 0};
    for (std::size_t r = roots.first[i]; r < roots.first[i + 1]; ++r) {
      const Vec p = {roots.probe.at[0][r], roots.probe.at[1][r], roots.probe.at[2][r]};
      const Vec g = roots.probe.gradient(r);
      const double len = length(g);
      const auto si = static_cast<std::size_t>(node.sheet_of_edge[roots.edge[r]]);
      QuadraticError& q = sheet[si];
      if (const double d = std::fabs(roots.probe.out[0][r]) / len; d < frames[i].root_distance[si])
        frames[i].root_distance[si] = d, frames[i].root[si] = p, frames[i].root_gradient[si] = g;
      if (std::isfinite(len) && len > 0) {
        const Vec n = {g[0] / len, g[1] / len, g[2] / len};
        if (length(first_normal) == 0) first_normal = n;
        frames[i].creased = frames[i].creased || dot(n, first_normal) < crease_cosine;
        q.add(p, n);
        slope += len;
      } else {
        q.add_mass(p);
      }
    }
    frames[i].slope = slope / static_cast<double>(roots.first[i + 1] - roots.first[i]);
    // Where the normals agree, the planes' minimum is the mean moved along
    // the normal, which the projection does anyway: the mean will do.
    for (int s = 0; s < node.sheets; ++s) {
      const QuadraticError& q = sheet[static_cast<std::size_t>(s)];
      node.vertex[static_cast<std::size_t>(s)] = frames[i].creased ? q.minimum(frames[i].lo, frames[i].hi, false) : q.mass();
    }
    combined[i] = node.sheets > 1 ? QuadraticError::of_sheets(std::span(sheet).first(static_cast<std::size_t>(node.sheets))).minimum(frames[i].lo, frames[i].hi, true)
                                  : node.vertex[0];
  }
  return combined;
}

// Sheets that cross inside their node (a node of several sheets, or of one
// whose normals turn) become one vertex where they cross,
// found by Gauss-Newton steps on grad f = 0 from the minimum of all the
// sheets' planes, the Hessian by differences of the gradient: the steps of
// least length keep to the node's part of a crossing line, where the planes
// alone miss it once the sheets curve. They merge where the walk ends
// within half a node of the node with f and grad f nearly zero: a node
// beside a crossing line finds the line too, and the mesher welds the
// vertices that nodes on either side of it find (mesher.cpp).
void merge_crossing_sheets(const SurfaceFunctions& f, const std::vector<Vec>& combined, std::span<NodeSheets> nodes,
                           const std::vector<NodeFrame>& frames) {
  std::vector<std::size_t> asked;
  std::vector<Vec> at;
  for (std::size_t i = 0; i < nodes.size(); ++i)
    if (nodes[i].sheets > 1 || frames[i].creased) asked.push_back(i), at.push_back(combined[i]);
  Probe probe;
  for (int step = 0; step <= crossing_steps; ++step) {
    probe.clear();
    for (std::size_t k = 0; k < asked.size(); ++k) {
      probe.push(at[k]);
      if (step == crossing_steps) continue;
      for (std::size_t a = 0; a < 3; ++a) {
        Vec p = at[k];
        p[a] += difference_step * frames[asked[k]].h;
        probe.push(p);
      }
    }
    probe.run(f);
    const std::size_t stride = step == crossing_steps ? 1 : 4;
    for (std::size_t k = 0; k < asked.size(); ++k) {
      const NodeFrame& frame = frames[asked[k]];
      const Vec g = probe.gradient(stride * k);
      if (step == crossing_steps) {
        const double value = std::fabs(probe.out[0][k]);
        if (!(length(g) <= merge_slope * frame.slope && value <= merge_value * frame.h * frame.slope)) continue;
        NodeSheets& node = nodes[asked[k]];
        node.sheets = 1;
        for (std::int8_t& s : node.sheet_of_edge) s = s < 0 ? s : 0;
        node.vertex[0] = at[k];
        node.flags[0] = OnSingularity;
        continue;
      }
      Matrix3 hessian;
      for (std::size_t a = 0; a < 3; ++a) {
        const Vec ga = probe.gradient(stride * k + 1 + a);
        for (std::size_t r = 0; r < 3; ++r) hessian[r][a] = (ga[r] - g[r]) / (difference_step * frame.h);
      }
      const Vec d = least_squares_step(hessian, g, crossing_damping);
      const Vec next = {at[k][0] + d[0], at[k][1] + d[1], at[k][2] + d[2]};
      if (std::isfinite(next[0]) && std::isfinite(next[1]) && std::isfinite(next[2]) && within_reach(frame, next)) at[k] = next;
    }
  }
}

// Newton steps from each vertex onto f = 0 along the gradient, kept only
// while they stay within half a node of it (the nearest point of the sheet
// may lie just across a face); then the normals. Where the steps end no
// nearer f = 0 (to first order) than twice the sheet's best root, nor than
// a thousandth of a node, as in a gap between sheets closer than a node,
// the vertex is that root, nudged a hundredth of the way to the node's
// centre: the root's edge is shared by up to four nodes, and their
// vertices must not coincide. A vertex where |grad f|
// all but vanishes stays where its error function put it (a crease, an
// apex), and is singular.
void project_vertices(const SurfaceFunctions& f, std::span<NodeSheets> nodes, const std::vector<NodeFrame>& frames) {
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
        const bool singular = (node.flags[si] & OnSingularity) != 0 || !(len > 0) || !(len >= singular_slope * frames[i].slope) ||
                              !std::isfinite(value) || !std::isfinite(len);
        if (step == projection_steps || singular) {
          node.flags[si] = singular ? OnSingularity : 0;
          const double off = std::fabs(value) / len;
          const bool root = !singular && std::isfinite(frames[i].root_distance[si]) &&
                            !(off <= root_floor * frames[i].h || off <= 2 * frames[i].root_distance[si]);
          if (root)
            for (std::size_t a = 0; a < 3; ++a) {
              const double centre = 0.5 * (frames[i].lo[a] + frames[i].hi[a]);
              node.vertex[si][a] = frames[i].root[si][a] + root_nudge * (centre - frames[i].root[si][a]);
            }
          const Vec n = root ? frames[i].root_gradient[si] : g;
          const double n_len = length(n);
          const bool normal = !singular && n_len > 0 && std::isfinite(n_len);
          if (!singular && !normal) node.flags[si] = OnSingularity;
          for (std::size_t a = 0; a < 3; ++a) node.normal[si][a] = normal ? static_cast<float>(n[a] / n_len) : 0.0F;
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

void analyse_nodes(const SurfaceFunctions& f, const Lattice& lattice, std::span<const Cell> cells,
                   std::span<const std::array<double, 8>> corners, std::span<NodeSheets> nodes) {
  std::vector<NodeFrame> frames(cells.size());
  for (std::size_t i = 0; i < cells.size(); ++i) {
    nodes[i].cell = cells[i];
    nodes[i].corner = corners[i];
    nodes[i].sheets = group_sheets(nodes[i]);
    nodes[i].flags.fill(0);
    nodes[i].id.fill(0);
    frames[i] = frame_of(lattice, cells[i]);
  }
  const Roots roots = edge_roots(f, lattice, nodes);
  const std::vector<Vec> combined = place_vertices(roots, nodes, frames);
  merge_crossing_sheets(f, combined, nodes, frames);
  project_vertices(f, nodes, frames);
  for (std::size_t i = 0; i < nodes.size(); ++i) merge_coincident_sheets(nodes[i], frames[i].h);
}

}  // namespace isocloud::runtime::mesh
