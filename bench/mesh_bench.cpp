// isocloud-bench mesh: `isocloud mesh` on the paper's Table III surfaces at
// depth 8, as a user runs it (wall seconds and peak memory of the process),
// against scikit-image's marching cubes on the same 257^3 grid of f, with
// the largest distance of each mesh's vertices from the surface.
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "commands.h"
#include "isocloud/runtime/mesh.h"
#include "isocloud/runtime/plotting_rules.h"
#include "isocloud/scene/session.h"
#include "paper_surfaces.h"

namespace isocloud::bench {

namespace {

constexpr int depth = 8;

struct Child {
  double seconds = 0, peak_mb = 0;
  int status = -1;
};

// Runs argv as a child process, with its wall time and peak memory.
Child run_child(const std::vector<std::string>& args) {
  std::vector<char*> argv;
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  const auto start = std::chrono::steady_clock::now();
  const pid_t pid = fork();
  if (pid == 0) {
    std::freopen("/dev/null", "w", stdout);
    execv(argv[0], argv.data());
    _exit(127);
  }
  Child child;
  rusage usage{};
  wait4(pid, &child.status, 0, &usage);
  child.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  child.peak_mb = static_cast<double>(usage.ru_maxrss) / 1024.0;
  return child;
}

// An upper bound on each point's distance from f = 0, the same for both
// meshes and sound where f is continuous: along 14 directions (the axes, the
// cube's diagonals, both ways), steps doubling from 1e-9 find the nearest
// change of sign, which 12 bisections then narrow; the least over the
// directions bounds the distance. A point where f is 0 is on the surface.
struct Distance {
  double largest = 0;
  std::size_t unbounded = 0;  // vertices with no sign change within half a box unit on any line
};

Distance largest_distance(const runtime::SurfaceFunctions& f, const std::vector<float>& xyz) {
  const std::size_t n = xyz.size() / 3;
  std::vector<double> px(n), py(n), pz(n), value(n);
  for (std::size_t i = 0; i < n; ++i) px[i] = xyz[3 * i], py[i] = xyz[3 * i + 1], pz[i] = xyz[3 * i + 2];
  f.batch(n, px.data(), py.data(), pz.data(), value.data());
  std::vector<double> best(n, INFINITY);
  for (std::size_t i = 0; i < n; ++i)
    if (value[i] == 0) best[i] = 0;
  std::vector<std::array<double, 3>> directions;
  for (int a = 0; a < 3; ++a)
    for (double s : {-1.0, 1.0}) {
      std::array<double, 3> d{0, 0, 0};
      d[static_cast<std::size_t>(a)] = s;
      directions.push_back(d);
    }
  for (double sx : {-1.0, 1.0})
    for (double sy : {-1.0, 1.0})
      for (double sz : {-1.0, 1.0}) directions.push_back({sx / std::sqrt(3.0), sy / std::sqrt(3.0), sz / std::sqrt(3.0)});
  std::vector<std::size_t> active;
  std::vector<double> x, y, z, out;
  const auto evaluate = [&](const std::vector<std::size_t>& at, const std::vector<double>& t, const std::array<double, 3>& d) {
    x.resize(at.size()), y.resize(at.size()), z.resize(at.size()), out.resize(at.size());
    for (std::size_t k = 0; k < at.size(); ++k) x[k] = px[at[k]] + t[k] * d[0], y[k] = py[at[k]] + t[k] * d[1], z[k] = pz[at[k]] + t[k] * d[2];
    if (!at.empty()) f.batch(at.size(), x.data(), y.data(), z.data(), out.data());
  };
  const auto changed = [&](std::size_t i, double v) { return std::isfinite(v) && (v == 0 || (v < 0) != (value[i] < 0)); };
  for (const auto& d : directions) {
    std::vector<double> lo(n, 0), hi(n, 0);
    std::vector<std::size_t> found;
    for (double t = 1e-9; t < 0.5; t *= 2) {
      active.clear();
      for (std::size_t i = 0; i < n; ++i)
        if (std::isfinite(value[i]) && best[i] > t && hi[i] == 0) active.push_back(i);
      if (active.empty()) break;
      evaluate(active, std::vector<double>(active.size(), t), d);
      for (std::size_t k = 0; k < active.size(); ++k)
        if (changed(active[k], out[k])) lo[active[k]] = t / 2, hi[active[k]] = t, found.push_back(active[k]);
    }
    for (int step = 0; step < 12; ++step) {
      std::vector<double> mid(found.size());
      for (std::size_t k = 0; k < found.size(); ++k) mid[k] = 0.5 * (lo[found[k]] + hi[found[k]]);
      evaluate(found, mid, d);
      for (std::size_t k = 0; k < found.size(); ++k) (changed(found[k], out[k]) ? hi : lo)[found[k]] = mid[k];
    }
    for (std::size_t i : found) best[i] = std::min(best[i], hi[i]);
  }
  Distance d;
  for (double b : best) {
    if (std::isfinite(b)) d.largest = std::max(d.largest, b);
    else ++d.unbounded;
  }
  return d;
}

std::vector<float> read_floats(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::vector<float> values;
  float v;
  while (in.read(reinterpret_cast<char*>(&v), sizeof v)) values.push_back(v);
  return values;
}

struct MarchingCubes {
  double seconds = 0;
  Distance distance;
  long triangles = 0;
  bool ran = false;
};

// f on the grid of the box's lattice corners, marching cubes in Debian's
// python3 (bench/marching_cubes.py), its vertices read back.
MarchingCubes marching_cubes(const runtime::SurfaceFunctions& f, const runtime::Box& box, const std::filesystem::path& folder) {
  const std::int64_t n = (std::int64_t{1} << depth) + 1;
  std::vector<double> x(static_cast<std::size_t>(n * n)), y(x.size()), z(x.size()), v(x.size());
  {
    std::ofstream grid(folder / "grid.f64", std::ios::binary);
    for (std::int64_t i = 0; i < n; ++i) {
      for (std::int64_t j = 0; j < n; ++j)
        for (std::int64_t k = 0; k < n; ++k) {
          const auto at = static_cast<std::size_t>(j * n + k);
          x[at] = runtime::rules::lattice_coordinate(box.lo[0], box.hi[0], i, depth);
          y[at] = runtime::rules::lattice_coordinate(box.lo[1], box.hi[1], j, depth);
          z[at] = runtime::rules::lattice_coordinate(box.lo[2], box.hi[2], k, depth);
        }
      f.batch(x.size(), x.data(), y.data(), z.data(), v.data());
      grid.write(reinterpret_cast<const char*>(v.data()), static_cast<std::streamsize>(v.size() * sizeof(double)));
    }
  }
  const std::string script = std::string(ISOCLOUD_BENCH_DIR) + "/marching_cubes.py";
  const std::string command = "/usr/bin/python3 " + script + " " + (folder / "grid.f64").string() + " " + std::to_string(n) + " " +
                              (folder / "mc.f32").string() + " > " + (folder / "mc.json").string();
  MarchingCubes mc;
  if (std::system(command.c_str()) != 0) return mc;
  const nlohmann::json said = nlohmann::json::parse(std::ifstream(folder / "mc.json"));
  mc.seconds = said["seconds"];
  mc.triangles = said["triangles"];
  std::vector<float> verts = read_floats(folder / "mc.f32");
  // Grid units to the box's coordinates.
  for (std::size_t i = 0; i < verts.size(); ++i) {
    const std::size_t a = i % 3;
    verts[i] = static_cast<float>(box.lo[a] + (box.hi[a] - box.lo[a]) * verts[i] / static_cast<double>(n - 1));
  }
  mc.distance = largest_distance(f, verts);
  mc.ran = true;
  return mc;
}

}  // namespace

int run_mesh_bench(const parser::SurfaceLibrary& library) {
  const std::filesystem::path folder = std::filesystem::temp_directory_path() / ("isocloud-mesh-bench-" + std::to_string(getpid()));
  std::filesystem::create_directories(folder);
  scene::Session session(library, 2);
  std::printf("isocloud mesh at depth %d (mvf, pruning, 2 threads) against scikit-image's marching cubes on the same %d^3 grid\n", depth,
              (1 << depth) + 1);
  std::printf("%-14s %9s %10s %8s %11s | %9s %10s %11s | %s\n", "surface", "ours s", "triangles", "peak MB", "max dist",
              "MC s", "triangles", "max dist", "ours closer");
  for (const std::string& name : paper_surfaces()) {
    const scene::Scene scene = scene::scene_of({{"formula", name}, {}});
    scene::Run run;
    run.depth = depth;
    const runtime::Box box = session.box_of(scene, run);
    const runtime::SurfaceFunctions& f = session.functions(session.load(scene.surfaces.front()).plotted, run.test, run.backend);
    // Once to fill the kernel cache, then timed as a user runs it.
    const std::vector<std::string> args = {ISOCLOUD_PROGRAM, "mesh", name, "--depth", std::to_string(depth), "--threads", "2", "-o",
                                           (folder / "m.ply").string(), "--stats", (folder / "m.json").string()};
    run_child(args);
    const Child ours = run_child(args);
    const nlohmann::json stats = nlohmann::json::parse(std::ifstream(folder / "m.json"));
    runtime::MeshBuffer buffer;
    runtime::MeshOptions options;
    options.engine.box = box;
    options.engine.depth = depth;
    options.engine.threads = 2;
    runtime::mesh_surface(f, options, buffer);
    std::vector<float> xyz;
    for (const auto& vertex : buffer.vertices)
      if ((vertex.flags & (runtime::OnLine | runtime::IsolatedPoint | runtime::UnmeshedPoint)) == 0) xyz.insert(xyz.end(), vertex.position.begin(), vertex.position.end());
    const Distance ours_off = largest_distance(f, xyz);
    const MarchingCubes mc = marching_cubes(f, box, folder);
    std::printf("%-14s %9.3f %10ld %8.0f %11.2e | %9.3f %10ld %11.2e | %s", name.c_str(), ours.seconds,
                static_cast<long>(stats["triangles"]), ours.peak_mb, ours_off.largest, mc.seconds, mc.triangles, mc.distance.largest,
                !mc.ran ? "no MC" : ours_off.largest < mc.distance.largest ? "yes" : "no");
    if (ours_off.unbounded + mc.distance.unbounded > 0)
      std::printf(" (no bound: %zu ours, %zu MC)", ours_off.unbounded, mc.distance.unbounded);
    std::printf("\n");
  }
  std::filesystem::remove_all(folder);
  std::printf("\nours s: `isocloud mesh` wall, kernels cached, writing the PLY; MC s: skimage.measure.marching_cubes alone, f's grid given.\n");
  std::printf("max dist: the largest, over a mesh's vertices, of a bound on the distance from f = 0 (the nearest sign change along 14 lines); line, point and unmeshed vertices left out.\n");
  return 0;
}

}  // namespace isocloud::bench
