// isocloud-bench mesh: `isocloud mesh` on the paper's Table III surfaces at
// depth 8, as a user runs it (wall seconds and peak memory of the process),
// against scikit-image's marching cubes on the same 257^3 grid of f, with
// the largest distance of each mesh's vertices from the surface.
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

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

// The distance of each point from f = 0: Newton's steps along the gradient
// until |f| stops falling, or the first-order |f| / |grad f| where they fail.
double largest_distance(const runtime::SurfaceFunctions& f, const std::vector<float>& xyz) {
  const std::size_t n = xyz.size() / 3;
  std::vector<double> x(n), y(n), z(n), v(n), gx(n), gy(n), gz(n);
  for (std::size_t i = 0; i < n; ++i) x[i] = xyz[3 * i], y[i] = xyz[3 * i + 1], z[i] = xyz[3 * i + 2];
  const std::vector<double> x0 = x, y0 = y, z0 = z;
  std::vector<double> first(n);
  for (int step = 0; step < 8; ++step) {
    f.gradient_batch(n, x.data(), y.data(), z.data(), v.data(), gx.data(), gy.data(), gz.data());
    for (std::size_t i = 0; i < n; ++i) {
      const double g2 = gx[i] * gx[i] + gy[i] * gy[i] + gz[i] * gz[i];
      if (step == 0) first[i] = std::fabs(v[i]) / std::sqrt(g2);
      if (!(g2 > 0) || !std::isfinite(v[i])) continue;
      x[i] -= v[i] * gx[i] / g2, y[i] -= v[i] * gy[i] / g2, z[i] -= v[i] * gz[i] / g2;
    }
  }
  f.batch(n, x.data(), y.data(), z.data(), v.data());
  double largest = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double moved = std::hypot(x[i] - x0[i], y[i] - y0[i], z[i] - z0[i]);
    const double d = std::fabs(v[i]) < 1e-9 * (1 + std::fabs(first[i])) && std::isfinite(moved) ? moved : first[i];
    if (std::isfinite(d)) largest = std::max(largest, d);
  }
  return largest;
}

std::vector<float> read_floats(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::vector<float> values;
  float v;
  while (in.read(reinterpret_cast<char*>(&v), sizeof v)) values.push_back(v);
  return values;
}

struct MarchingCubes {
  double seconds = 0, largest = 0;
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
  mc.largest = largest_distance(f, verts);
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
      if ((vertex.flags & (runtime::OnLine | runtime::IsolatedPoint)) == 0) xyz.insert(xyz.end(), vertex.position.begin(), vertex.position.end());
    const double our_largest = largest_distance(f, xyz);
    const MarchingCubes mc = marching_cubes(f, box, folder);
    std::printf("%-14s %9.3f %10ld %8.0f %11.2e | %9.3f %10ld %11.2e | %s\n", name.c_str(), ours.seconds,
                static_cast<long>(stats["triangles"]), ours.peak_mb, our_largest, mc.seconds, mc.triangles, mc.largest,
                !mc.ran ? "no MC" : our_largest < mc.largest ? "yes" : "no");
  }
  std::filesystem::remove_all(folder);
  std::printf("\nours s: `isocloud mesh` wall, kernels cached, writing the PLY; MC s: skimage.measure.marching_cubes alone, f's grid given.\n");
  std::printf("max dist: largest distance of a mesh vertex from f = 0 (Newton's steps, or |f|/|grad f| where they fail); polyline vertices left out.\n");
  return 0;
}

}  // namespace isocloud::bench
