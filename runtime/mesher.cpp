// The mesher's slabs (slab_mesher.h): the engine's runs, the nodes they name,
// the vertices and welds, and the lines and points left for the end.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>

#include <tbb/parallel_for.h>

#include "slab_mesher.h"

namespace isocloud::runtime::mesh {

namespace {

constexpr std::size_t chunk_nodes = 2048;
constexpr std::uint32_t unwritten = 0xffffffffU;
// Singular vertices of neighbouring nodes nearer than this (in node sides) are one.
constexpr double weld_distance = 0.2;
// The engine's points a slab may hold: each becomes a node of some 300 bytes.
constexpr std::size_t slab_point_budget = 4'000'000;

std::array<float, 3> to_float(const Vec& v) { return {static_cast<float>(v[0]), static_cast<float>(v[1]), static_cast<float>(v[2])}; }

}  // namespace

// The box's nodes, moved down by lattice_shift of a node: the top of the
// box, that fraction of a node, is left out (docs/mesh.md). Larger nodes
// reaching past the box were tried, and moved Steiner's rays near node faces,
// where the engine's pruning drops some of their nodes.
Lattice shifted_lattice(const EngineOptions& options) {
  Lattice lattice{options.box, options.depth};
  const Vec h = lattice.side();
  for (std::size_t a = 0; a < 3; ++a) lattice.box.lo[a] -= lattice_shift * h[a], lattice.box.hi[a] -= lattice_shift * h[a];
  return lattice;
}

// Slabs of options_.slab_layers layers, each halved (down to
// loose_reach layers) while its engine run would pass the slab's point
// budget: the memory a slab takes stays bounded whatever the depth.
MeshStats SlabMesher::run() {
  const auto start = std::chrono::steady_clock::now();
  const std::int64_t layers = lattice_.cells();
  std::int64_t per_slab = std::max<std::int64_t>(loose_reach, options_.slab_layers);
  for (std::int64_t z0 = 0; z0 < layers;) {
    const std::int64_t z1 = std::min(layers, z0 + per_slab);
    const SlabOutcome outcome = mesh_slab(z0, z1);
    if (outcome == SlabOutcome::TooManyPoints && z1 - z0 > loose_reach) {
      per_slab = std::max<std::int64_t>(loose_reach, (z1 - z0) / 2);
      stats_.stopped = StopReason::Finished;
      continue;
    }
    if (outcome != SlabOutcome::Meshed) return stats_;
    z0 = z1;
  }
  write_singular_crossings();
  stats_.surface_triangles = stats_.triangles;
  // Without a surface the caller refuses the mesh: its loose parts, maybe a
  // whole box of nodes (f = 0 x), are not worth tracing.
  if (stats_.surface_triangles > 0) write_loose_parts();
  stats_.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return stats_;
}

// The engine on the slab's layers of nodes and one more on each side (the
// lattice zeros of a node outside may belong to a node inside).
SlabMesher::SlabOutcome SlabMesher::mesh_slab(std::int64_t z0, std::int64_t z1) {
  EngineOptions engine = options_.engine;
  engine.max_points = std::min(engine.max_points, slab_point_budget);
  engine.render_point = RenderPoint::Center;  // names its node exactly
  engine.box = lattice_.box;
  const Vec h = lattice_.side();
  Box region = lattice_.box;
  region.lo[2] = lattice_.coordinate(2, z0 - 1) + 0.5 * h[2];
  region.hi[2] = lattice_.coordinate(2, z1 + 1) - 0.5 * h[2];
  engine.region = region;
  const double layers = static_cast<double>(lattice_.cells());
  if (options_.engine.progress)
    engine.progress = [&, z0, z1, layers](double fraction) {
      options_.engine.progress((static_cast<double>(z0) + fraction * static_cast<double>(z1 - z0)) / layers);
    };
  const PointCloud cloud = generate(f_, engine);
  stats_.engine_seconds += cloud.stats.seconds;
  if (cloud.stats.stopped != StopReason::Finished) {
    stats_.stopped = cloud.stats.stopped;
    return cloud.stats.stopped == StopReason::PointBudget ? SlabOutcome::TooManyPoints : SlabOutcome::Stopped;
  }
  std::vector<std::array<double, 8>> corners;
  const std::vector<Candidate> found = candidates(cloud, z0, z1, corners);
  std::vector<Cell> meshed, loose;
  std::vector<std::array<double, 8>> meshed_corners;
  for (std::size_t i = 0; i < found.size(); ++i) {
    if (found[i].cell[2] < z0 || found[i].cell[2] >= z1) continue;
    if (has_sign_change(corners[i])) {
      meshed.push_back(found[i].cell), meshed_corners.push_back(corners[i]);
    } else if (found[i].from_engine) {
      loose_.add(found[i].cell, found[i].position);
      loose.push_back(found[i].cell);
    }
  }
  std::vector<NodeSheets> nodes = analyse(meshed, meshed_corners);
  NodeMap map;
  map.nodes = std::move(nodes);
  map.build();
  write_vertices(map);
  write_quads(map);
  write_singular_triangles();
  write_crossings(map);
  attach_loose(map, loose, z0);
  stats_.mesh_nodes += map.nodes.size();
  stats_.line_nodes += loose.size();
  kept_.nodes.clear();
  for (NodeSheets& node : map.nodes)
    if (node.cell[2] >= z1 - loose_reach) kept_.nodes.push_back(std::move(node));
  kept_.build();
  return SlabOutcome::Meshed;
}

// The nodes of the engine's points in and beside the slab, and where a
// node has a zero at a corner, its neighbours in the slab: the engine
// holds a zero shared by several nodes in one of them only.
std::vector<SlabMesher::Candidate> SlabMesher::candidates(const PointCloud& cloud, std::int64_t z0, std::int64_t z1,
                                                         std::vector<std::array<double, 8>>& corners) {
  std::unordered_map<std::uint64_t, std::size_t> seen;
  std::vector<Candidate> found;
  const auto add = [&](const Cell& c, bool from_engine, const Vec& p) {
    if (c[2] < z0 - 1 || c[2] > z1 || !seen.emplace(cell_key(c), found.size()).second) return;
    found.push_back({c, from_engine, p});
  };
  // The engine's points are node centres (RenderPoint::Center) but for
  // quandaries it proved, which lie on a zero in their node and may lie, in
  // floats, on a face: the node across it is tried too.
  const Vec h = lattice_.side();
  for (const CloudPoint& p : cloud.points) {
    const Vec at = {p.position[0], p.position[1], p.position[2]};
    const Cell cell = lattice_.cell_of(at);
    add(cell, true, at);
    for (std::size_t a = 0; a < 3; ++a) {
      const double along = (at[a] - lattice_.coordinate(a, cell[a])) / h[a];
      Cell across = cell;
      across[a] += along < 1e-3 ? -1 : along > 1 - 1e-3 ? 1 : 0;
      if (across != cell && across[a] >= 0 && across[a] < lattice_.cells()) add(across, false, {});
    }
  }
  corners = corners_of(found);
  const std::size_t engine_found = found.size();
  for (std::size_t i = 0; i < engine_found; ++i) {
    if (std::none_of(corners[i].begin(), corners[i].end(), [](double v) { return v == 0; })) continue;
    for (const Cell& o : neighbour_offsets()) {
      const Cell c = {found[i].cell[0] + o[0], found[i].cell[1] + o[1], found[i].cell[2] + o[2]};
      if (c[0] >= 0 && c[1] >= 0 && c[0] < lattice_.cells() && c[1] < lattice_.cells() && c[2] >= z0 && c[2] < z1)
        add(c, false, {});
    }
  }
  const std::vector<Candidate> expanded(found.begin() + static_cast<std::ptrdiff_t>(engine_found), found.end());
  const std::vector<std::array<double, 8>> more = corners_of(expanded);
  corners.insert(corners.end(), more.begin(), more.end());
  return found;
}

std::vector<std::array<double, 8>> SlabMesher::corners_of(const std::vector<Candidate>& found) {
  std::vector<Cell> cells(found.size());
  std::transform(found.begin(), found.end(), cells.begin(), [](const Candidate& c) { return c.cell; });
  std::vector<std::array<double, 8>> corners(cells.size());
  arena_.execute([&] {
    tbb::parallel_for(std::size_t{0}, (cells.size() + chunk_nodes - 1) / chunk_nodes, [&](std::size_t k) {
      const std::size_t first = k * chunk_nodes, n = std::min(chunk_nodes, cells.size() - first);
      const auto part = corner_values(f_, lattice_, std::span(cells).subspan(first, n));
      std::copy(part.begin(), part.end(), corners.begin() + static_cast<std::ptrdiff_t>(first));
    });
  });
  return corners;
}

std::vector<NodeSheets> SlabMesher::analyse(const std::vector<Cell>& cells, const std::vector<std::array<double, 8>>& corners) {
  std::vector<std::size_t> order(cells.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  // The key orders cells by z, then y, then x.
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return cell_key(cells[a]) < cell_key(cells[b]); });
  std::vector<Cell> sorted(cells.size());
  std::vector<std::array<double, 8>> sorted_corners(cells.size());
  for (std::size_t i = 0; i < order.size(); ++i) sorted[i] = cells[order[i]], sorted_corners[i] = corners[order[i]];
  std::vector<NodeSheets> nodes(cells.size());
  arena_.execute([&] {
    tbb::parallel_for(std::size_t{0}, (cells.size() + chunk_nodes - 1) / chunk_nodes, [&](std::size_t k) {
      const std::size_t first = k * chunk_nodes, n = std::min(chunk_nodes, cells.size() - first);
      analyse_nodes(f_, lattice_, std::span(sorted).subspan(first, n), std::span(sorted_corners).subspan(first, n),
                          std::span(nodes).subspan(first, n));
    });
  });
  return nodes;
}

std::uint32_t SlabMesher::write_vertex(const Vec& p, const std::array<float, 3>& n, std::uint8_t flags) {
  sink_.vertex({to_float(p), n, flags});
  ++stats_.vertices;
  return next_id_++;
}

// Each sheet's vertex, written in the slab's order; a singular vertex within
// a fifth of a node of one written for a neighbouring node (the two sides of
// a crossing, which no node's sign changes join) takes that one's id, so
// that the sheets meet there.
void SlabMesher::write_vertices(NodeMap& slab) {
  for (NodeSheets& node : slab.nodes) node.id.fill(unwritten);
  for (NodeSheets& node : slab.nodes) {
    for (int s = 0; s < node.sheets; ++s) {
      const auto i = static_cast<std::size_t>(s);
      std::size_t t = 0;
      const NodeSheets* other = (node.flags[i] & OnSingularity) != 0 ? weld_to(slab, node, node.vertex[i], t) : nullptr;
      if (other == nullptr) {
        node.id[i] = write_vertex(node.vertex[i], node.normal[i], node.flags[i]);
        continue;
      }
      // The welded vertex's position, so that welds do not chain along a crossing.
      node.id[i] = other->id[t];
      node.vertex[i] = other->vertex[t];
    }
  }
}

const NodeSheets* SlabMesher::weld_to(const NodeMap& slab, const NodeSheets& node, const Vec& at, std::size_t& sheet) const {
  const Vec side = lattice_.side();
  const double reach = weld_distance * std::min({side[0], side[1], side[2]});
  for (const Cell& o : neighbour_offsets()) {
    const NodeSheets* other = node_at(slab, {node.cell[0] + o[0], node.cell[1] + o[1], node.cell[2] + o[2]});
    if (other == nullptr) continue;
    for (int t = 0; t < other->sheets; ++t) {
      const auto ti = static_cast<std::size_t>(t);
      if ((other->flags[ti] & OnSingularity) == 0 || other->id[ti] == unwritten) continue;
      const Vec& p = other->vertex[ti];
      if (std::hypot(p[0] - at[0], p[1] - at[1], p[2] - at[2]) < reach) {
        sheet = ti;
        return other;
      }
    }
  }
  return nullptr;
}

const NodeSheets* SlabMesher::node_at(const NodeMap& slab, const Cell& c) const {
  if (c[0] < 0 || c[1] < 0 || c[2] < 0) return nullptr;
  const std::uint64_t key = cell_key(c);
  if (const NodeSheets* n = slab.find(key)) return n;
  return kept_.find(key);
}

// Loose nodes near a meshed node (within loose_reach) take its
// nearest vertex, so that a ray starts where it leaves the surface: new
// loose nodes against the slab and the kept layers below, and the slab's
// bottom layers against the loose nodes below them.
void SlabMesher::attach_loose(const NodeMap& slab, const std::vector<Cell>& loose, std::int64_t z0) {
  const auto attach = [&](LooseNode& l, const NodeSheets& n) {
    for (int s = 0; s < n.sheets; ++s) LooseNodes::attach(l, n.id[static_cast<std::size_t>(s)], n.vertex[static_cast<std::size_t>(s)]);
  };
  for (const Cell& c : loose)
    for (const Cell& o : reach_offsets())
      if (const NodeSheets* n = node_at(slab, {c[0] + o[0], c[1] + o[1], c[2] + o[2]})) attach(*loose_.find(c), *n);
  for (const NodeSheets& n : slab.nodes) {
    if (n.cell[2] >= z0 + loose_reach) continue;
    for (const Cell& o : reach_offsets())
      if (n.cell[2] + o[2] < z0)
        if (LooseNode* l = loose_.find({n.cell[0] + o[0], n.cell[1] + o[1], n.cell[2] + o[2]})) attach(*l, n);
  }
}

void SlabMesher::write_closed(const ClosedSurface& s) {
  const std::uint32_t first = next_id_;
  for (std::size_t i = 0; i < s.vertices.size(); ++i) write_vertex(s.vertices[i], to_float(s.normals[i]), OnThickening);
  for (const auto& t : s.triangles) sink_.triangle({first + t[0], first + t[1], first + t[2]});
  stats_.triangles += s.triangles.size();
}

void SlabMesher::write_loose_parts() {
  const LooseParts parts = loose_parts(loose_, lattice_.side());
  const double r = options_.thicken;
  const auto position = [&](std::int64_t v) { return v >= 0 ? parts.vertices[static_cast<std::size_t>(v)] : parts.mesh_vertex_at.at(-1 - v); };
  if (r > 0) {
    for (const auto& line : parts.polylines) {
      std::vector<Vec> points(line.size());
      std::transform(line.begin(), line.end(), points.begin(), position);
      write_closed(tube(points, r));
    }
    for (const Vec& p : parts.isolated) write_closed(sphere(p, r));
    stats_.tubes = parts.polylines.size(), stats_.spheres = parts.isolated.size();
  } else {
    const std::uint32_t first = next_id_;
    for (const Vec& p : parts.vertices) write_vertex(p, {0, 0, 0}, OnLine);
    for (const auto& line : parts.polylines) {
      std::vector<std::uint32_t> ids(line.size());
      std::transform(line.begin(), line.end(), ids.begin(), [&](std::int64_t v) {
        return v >= 0 ? first + static_cast<std::uint32_t>(v) : static_cast<std::uint32_t>(-1 - v);
      });
      sink_.line(ids, MeshEdgeKind::Line);
      stats_.line_segments += ids.size() - 1;
    }
    for (const Vec& p : parts.isolated) sink_.point(write_vertex(p, {0, 0, 0}, IsolatedPoint));
    stats_.lines = parts.polylines.size(), stats_.isolated_points = parts.isolated.size();
  }
  for (const Vec& p : parts.unmeshed_points) sink_.point(write_vertex(p, {0, 0, 0}, UnmeshedPoint));
  stats_.unmeshed_points = parts.unmeshed_points.size();
}

}  // namespace isocloud::runtime::mesh

namespace isocloud::runtime {

MeshStats mesh_surface(const SurfaceFunctions& f, const MeshOptions& options, MeshSink& sink) {
  if (options.engine.depth < min_plot_depth || options.engine.depth > max_mesh_depth)
    throw std::invalid_argument("the mesh depth must be from " + std::to_string(min_plot_depth) + " to " + std::to_string(max_mesh_depth) +
                                " (a sphere at depth 12 is some 10^8 triangles, gigabytes of file); `isocloud points` goes deeper");
  if (!(options.thicken >= 0) || !std::isfinite(options.thicken)) throw std::invalid_argument("the thickening radius must be a finite number >= 0");
  mesh::SlabMesher mesher(f, options, sink);
  return mesher.run();
}

}  // namespace isocloud::runtime
