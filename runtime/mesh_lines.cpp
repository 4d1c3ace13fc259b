#include "mesh_lines.h"

#include <algorithm>
#include <cmath>
#include <deque>
#include <map>
#include <numeric>
#include <set>
#include <unordered_map>

#include "union_find.h"

namespace isocloud::runtime::mesh {

namespace {

// Nodes this many hops (of up to loose_reach nodes) apart from the start
// make one bead of a polyline: beads about two nodes apart follow a ray
// closely without zigzagging across its one or two nodes of thickness.
constexpr std::int64_t band_hops = 1;
// A bead wider than this many node diagonals is not on a line: the nodes
// spread in two directions (a sheet).
constexpr double widest_bead = 4;
// A group no wider than this many node diagonals is a point.
constexpr double point_extent = 2;

struct Extent {
  Vec3 lo{INFINITY, INFINITY, INFINITY}, hi{-INFINITY, -INFINITY, -INFINITY};
  void add(const Vec3& p) {
    for (std::size_t a = 0; a < 3; ++a) lo[a] = std::min(lo[a], p[a]), hi[a] = std::max(hi[a], p[a]);
  }
  double diagonal() const { return distance(lo, hi); }
};

using Sets = UnionFind<std::vector<std::size_t>>;

// One connected group of loose nodes, as indices into the nodes.
class Component {
 public:
  // members: nodes away from the mesh; touching: those of them near a node
  // beside the mesh, with that node's mesh vertex.
  Component(const LooseNodes& loose, std::vector<std::uint32_t> members, std::map<std::uint32_t, std::pair<std::int64_t, Vec3>> touching)
      : loose_(loose), members_(std::move(members)), touching_(std::move(touching)) {}

  // Hops from the nodes beside the mesh, or from one end of the group.
  void measure_levels();
  // Beads: nodes of one band of levels that touch one another.
  bool make_beads(double node_diagonal);
  void write(LooseParts& parts, double node_diagonal) const;

 private:
  template <class Visit>
  void neighbours(std::uint32_t node, Visit visit) const {
    for (const Cell& o : reach_offsets()) {
      const Cell& c = loose_.nodes()[node].cell;
      const LooseNode* n = loose_.find({c[0] + o[0], c[1] + o[1], c[2] + o[2]});
      if (n != nullptr && n->mesh_vertex < 0) visit(static_cast<std::uint32_t>(n - loose_.nodes().data()));
    }
  }
  std::map<std::uint32_t, std::int64_t> breadth_first(const std::vector<std::uint32_t>& sources) const;
  void drop_spurs(std::vector<std::vector<std::size_t>>& adjacent, double node_diagonal) const;

  const LooseNodes& loose_;
  std::vector<std::uint32_t> members_;
  std::map<std::uint32_t, std::pair<std::int64_t, Vec3>> touching_;
  std::map<std::uint32_t, std::int64_t> level_;
  std::map<std::uint32_t, std::size_t> bead_of_;
  std::vector<Vec3> bead_at_;
  std::vector<std::int64_t> bead_mesh_vertex_;  // the mesh vertex a bead of band 0 touches, or -1
  std::set<std::pair<std::size_t, std::size_t>> links_;
};

std::map<std::uint32_t, std::int64_t> Component::breadth_first(const std::vector<std::uint32_t>& sources) const {
  std::map<std::uint32_t, std::int64_t> level;
  std::deque<std::uint32_t> queue;
  for (std::uint32_t s : sources) level[s] = 0, queue.push_back(s);
  while (!queue.empty()) {
    const std::uint32_t u = queue.front();
    queue.pop_front();
    neighbours(u, [&](std::uint32_t v) {
      if (level.emplace(v, level[u] + 1).second) queue.push_back(v);
    });
  }
  return level;
}

void Component::measure_levels() {
  std::vector<std::uint32_t> sources;
  for (const auto& [m, vertex] : touching_) sources.push_back(m);
  if (sources.empty()) {
    // A free line: from the node farthest from an arbitrary one, an end.
    const auto first = breadth_first({members_.front()});
    const auto far = std::max_element(first.begin(), first.end(), [](const auto& a, const auto& b) { return a.second < b.second; });
    sources.push_back(far->first);
  }
  level_ = breadth_first(sources);
}

bool Component::make_beads(double node_diagonal) {
  // Union-find over the component's own members, not all loose nodes.
  std::unordered_map<std::uint32_t, std::size_t> local;
  for (std::uint32_t u : members_) local.emplace(u, local.size());
  Sets beads(std::vector<std::size_t>(members_.size()));
  for (std::uint32_t u : members_)
    neighbours(u, [&](std::uint32_t v) {
      if (level_[u] / band_hops == level_[v] / band_hops) beads.join(local.at(u), local.at(v));
    });
  std::map<std::size_t, std::size_t> bead_index;
  std::vector<Extent> extent;
  std::vector<std::size_t> count;
  for (std::uint32_t u : members_) {
    const auto [it, added] = bead_index.emplace(beads.find(local.at(u)), bead_at_.size());
    if (added) bead_at_.push_back({0, 0, 0}), extent.emplace_back(), count.push_back(0), bead_mesh_vertex_.push_back(-1);
    const std::size_t b = it->second;
    bead_of_[u] = b;
    const LooseNode& node = loose_.nodes()[u];
    for (std::size_t a = 0; a < 3; ++a) bead_at_[b][a] += node.position[a];
    extent[b].add(node.position);
    ++count[b];
  }
  for (std::size_t b = 0; b < bead_at_.size(); ++b) {
    for (double& c : bead_at_[b]) c /= static_cast<double>(count[b]);
    if (extent[b].diagonal() > widest_bead * node_diagonal) return false;
  }
  // A first bead ends at the mesh vertex nearest it among those its nodes touch.
  std::vector<double> nearest(bead_at_.size(), INFINITY);
  for (const auto& [u, vertex] : touching_) {
    const std::size_t b = bead_of_[u];
    const double d = distance(bead_at_[b], vertex.second);
    if (level_[u] == 0 && d < nearest[b]) nearest[b] = d, bead_mesh_vertex_[b] = vertex.first;
  }
  for (std::uint32_t u : members_)
    neighbours(u, [&](std::uint32_t v) {
      if (level_[v] / band_hops + 1 == level_[u] / band_hops) links_.insert({bead_of_[v], bead_of_[u]});
    });
  return true;
}

// The bead graph as polylines: chains between beads that do not have two
// links (ends and branchings), then the cycles left.
void Component::write(LooseParts& parts, double node_diagonal) const {
  std::vector<std::vector<std::size_t>> adjacent(bead_at_.size());
  for (const auto& [a, b] : links_) adjacent[a].push_back(b), adjacent[b].push_back(a);
  drop_spurs(adjacent, node_diagonal);
  // A bead's vertex, added when a polyline first passes it.
  std::vector<std::int64_t> vertex(bead_at_.size(), -1);
  const auto id = [&](std::size_t b) {
    if (vertex[b] < 0) vertex[b] = static_cast<std::int64_t>(parts.vertices.size()), parts.vertices.push_back(bead_at_[b]);
    return vertex[b];
  };
  std::set<std::pair<std::size_t, std::size_t>> used;
  const auto walk = [&](std::size_t from, std::size_t next) {
    std::vector<std::int64_t> line;
    if (bead_mesh_vertex_[from] >= 0) line.push_back(-1 - bead_mesh_vertex_[from]);
    line.push_back(id(from));
    std::size_t prev = from, at = next;
    used.insert(std::minmax(prev, at));
    while (true) {
      line.push_back(id(at));
      if (adjacent[at].size() != 2) break;
      const std::size_t after = adjacent[at][0] == prev ? adjacent[at][1] : adjacent[at][0];
      if (!used.insert(std::minmax(at, after)).second) break;
      prev = at, at = after;
    }
    if (adjacent[at].size() == 1 && bead_mesh_vertex_[at] >= 0) line.push_back(-1 - bead_mesh_vertex_[at]);
    parts.polylines.push_back(std::move(line));
  };
  for (std::size_t b = 0; b < adjacent.size(); ++b)
    if (adjacent[b].size() != 2)
      for (std::size_t n : adjacent[b])
        if (!used.contains(std::minmax(b, n))) walk(b, n);
  for (std::size_t b = 0; b < adjacent.size(); ++b)
    for (std::size_t n : adjacent[b])
      if (!used.contains(std::minmax(b, n))) walk(b, n);
  // A bead touching the mesh with no link: one segment to the mesh.
  if (bead_at_.size() == 1 && bead_mesh_vertex_[0] >= 0) parts.polylines.push_back({-1 - bead_mesh_vertex_[0], id(0)});
}

// Where two fronts of the breadth-first levels meet (a loop, a handle seen
// from both ends), the nodes between them make a bead beside the meeting
// bead, with nothing beyond: a spur. Leaf beads that touch no mesh vertex,
// next to a branching bead and within a node diagonal and a half of it,
// are cut off.
void Component::drop_spurs(std::vector<std::vector<std::size_t>>& adjacent, double node_diagonal) const {
  for (std::size_t b = 0; b < adjacent.size(); ++b) {
    if (adjacent[b].size() != 1 || bead_mesh_vertex_[b] >= 0) continue;
    const std::size_t n = adjacent[b][0];
    if (adjacent[n].size() < 3 || !(distance(bead_at_[b], bead_at_[n]) < 1.5 * node_diagonal)) continue;
    adjacent[b].clear();
    adjacent[n].erase(std::find(adjacent[n].begin(), adjacent[n].end(), b));
  }
}

// The connected groups (within loose_reach) of the loose nodes away from
// the mesh: those beside it are in the mesh already.
std::vector<std::vector<std::uint32_t>> components(const LooseNodes& loose) {
  Sets sets(std::vector<std::size_t>(loose.nodes().size()));
  for (std::uint32_t u = 0; u < loose.nodes().size(); ++u)
    for (const Cell& o : reach_offsets()) {
      const Cell& c = loose.nodes()[u].cell;
      const LooseNode* n = loose.find({c[0] + o[0], c[1] + o[1], c[2] + o[2]});
      if (n != nullptr && n->mesh_vertex < 0 && loose.nodes()[u].mesh_vertex < 0) sets.join(u, static_cast<std::size_t>(n - loose.nodes().data()));
    }
  std::map<std::size_t, std::vector<std::uint32_t>> groups;
  for (std::uint32_t u = 0; u < loose.nodes().size(); ++u)
    if (loose.nodes()[u].mesh_vertex < 0) groups[sets.find(u)].push_back(u);
  std::vector<std::vector<std::uint32_t>> out;
  for (auto& [root, members] : groups) out.push_back(std::move(members));
  return out;
}

}  // namespace

const std::array<Cell, 26>& neighbour_offsets() {
  static const std::array<Cell, 26> offsets = [] {
    std::array<Cell, 26> o{};
    std::size_t n = 0;
    for (std::int64_t z = -1; z <= 1; ++z)
      for (std::int64_t y = -1; y <= 1; ++y)
        for (std::int64_t x = -1; x <= 1; ++x)
          if (x != 0 || y != 0 || z != 0) o[n++] = {x, y, z};
    return o;
  }();
  return offsets;
}

const std::vector<Cell>& reach_offsets() {
  static const std::vector<Cell> offsets = [] {
    std::vector<Cell> o;
    for (std::int64_t z = -loose_reach; z <= loose_reach; ++z)
      for (std::int64_t y = -loose_reach; y <= loose_reach; ++y)
        for (std::int64_t x = -loose_reach; x <= loose_reach; ++x)
          if (x != 0 || y != 0 || z != 0) o.push_back({x, y, z});
    return o;
  }();
  return offsets;
}

void LooseNodes::add(const Cell& cell, const Vec3& position) {
  if (index_.emplace(cell_key(cell), static_cast<std::uint32_t>(nodes_.size())).second) nodes_.push_back({cell, position});
}

LooseNode* LooseNodes::find(const Cell& cell) {
  if (cell[0] < 0 || cell[1] < 0 || cell[2] < 0) return nullptr;
  const auto it = index_.find(cell_key(cell));
  return it == index_.end() ? nullptr : &nodes_[it->second];
}

const LooseNode* LooseNodes::find(const Cell& cell) const { return const_cast<LooseNodes*>(this)->find(cell); }

void LooseNodes::attach(LooseNode& node, std::uint32_t vertex, const Vec3& at) {
  const double d = distance(node.position, at);
  if (node.mesh_vertex >= 0 && !(d < node.mesh_distance)) return;
  node.mesh_vertex = vertex, node.mesh_position = at, node.mesh_distance = d;
}

namespace {

// The members near a loose node beside the mesh, each with the mesh vertex
// of the nearest such node.
std::map<std::uint32_t, std::pair<std::int64_t, Vec3>> touching_mesh(const LooseNodes& loose, const std::vector<std::uint32_t>& members,
                                                    LooseParts& parts) {
  std::map<std::uint32_t, std::pair<std::int64_t, Vec3>> touching;
  for (std::uint32_t m : members) {
    const LooseNode& node = loose.nodes()[m];
    double nearest = INFINITY;
    for (const Cell& o : reach_offsets()) {
      const LooseNode* n = loose.find({node.cell[0] + o[0], node.cell[1] + o[1], node.cell[2] + o[2]});
      if (n == nullptr || n->mesh_vertex < 0 || !(distance(node.position, n->mesh_position) < nearest)) continue;
      nearest = distance(node.position, n->mesh_position);
      touching[m] = {n->mesh_vertex, n->mesh_position};
      parts.mesh_vertex_at[n->mesh_vertex] = n->mesh_position;
    }
  }
  return touching;
}

}  // namespace

LooseParts loose_parts(const LooseNodes& loose, const Vec3& side) {
  LooseParts parts;
  const double diagonal = std::hypot(side[0], side[1], side[2]);
  for (const std::vector<std::uint32_t>& members : components(loose)) {
    Extent extent;
    Vec3 mean{0, 0, 0};
    for (std::uint32_t m : members) {
      extent.add(loose.nodes()[m].position);
      for (std::size_t a = 0; a < 3; ++a) mean[a] += loose.nodes()[m].position[a] / static_cast<double>(members.size());
    }
    auto touching = touching_mesh(loose, members, parts);
    // A small group away from the mesh is a point; beside it, only one of a
    // node or two is part of the mesh's own singular point, and a longer one
    // is a short ray.
    if (extent.diagonal() <= (touching.empty() ? point_extent : 1.0) * diagonal) {
      if (!touching.empty()) ++parts.absorbed;
      else parts.isolated.push_back(mean);
      continue;
    }
    Component line(loose, members, std::move(touching));
    line.measure_levels();
    if (line.make_beads(diagonal)) {
      line.write(parts, diagonal);
    } else {
      for (std::uint32_t m : members) parts.unmeshed_points.push_back(loose.nodes()[m].position);
    }
  }
  return parts;
}

}  // namespace isocloud::runtime::mesh
