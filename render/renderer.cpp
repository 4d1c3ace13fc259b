#include "isocloud/render/renderer.h"

#include <algorithm>
#include <atomic>
#include <bit>
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>

#include <glm/geometric.hpp>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

namespace isocloud::render {

namespace {

// One z-buffer entry: the nearest point's depth (a positive float's bits
// order as the float does) above its index, so that the nearest point wins
// an atomic minimum whatever the order the threads splat in.
using Entry = std::uint64_t;
constexpr Entry empty_entry = std::numeric_limits<Entry>::max();

Entry entry(float depth, std::size_t index) { return static_cast<Entry>(std::bit_cast<std::uint32_t>(depth)) << 32 | index; }
float entry_depth(Entry e) { return std::bit_cast<float>(static_cast<std::uint32_t>(e >> 32)); }
std::size_t entry_index(Entry e) { return static_cast<std::size_t>(e & 0xffffffffU); }

void keep_nearest(std::atomic<Entry>& slot, Entry e) {
  Entry current = slot.load(std::memory_order_relaxed);
  while (e < current && !slot.compare_exchange_weak(current, e, std::memory_order_relaxed)) {
  }
}

glm::dvec3 vec(const float (&v)[3]) { return {v[0], v[1], v[2]}; }

class Pass {
 public:
  Pass(const Scene& scene, const RenderOptions& options, const Camera& camera)
      : scene_(scene), options_(options), camera_(camera),
        zbuffer_(static_cast<std::size_t>(camera.width()) * camera.height()) {
    for (auto& slot : zbuffer_) slot.store(empty_entry, std::memory_order_relaxed);
    for (const Light& light : options.shading.lights) {
      const glm::dvec3 d = light.direction[0] * camera.right() + light.direction[1] * camera.up() - light.direction[2] * camera.forward();
      lights_.push_back({glm::normalize(d), light.intensity});
    }
  }

  void splat() {
    const auto& points = scene_.points;
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, points.size(), 16384), [&](const auto& range) {
      for (std::size_t i = range.begin(); i != range.end(); ++i) {
        if (!scene_.marks.empty() && scene_.marks[i] == Mark::Hidden) continue;
        splat_point(i);
      }
    });
  }

  // Adds this pass's colours to `image` (and sets its depth, on the first pass).
  void accumulate(Image& image, bool first) const {
    tbb::parallel_for(0, camera_.height(), [&](int y) {
      for (int x = 0; x < camera_.width(); ++x) {
        const Entry e = zbuffer_[static_cast<std::size_t>(y) * camera_.width() + x].load(std::memory_order_relaxed);
        if (e == empty_entry) continue;
        const Rgb c = shade(entry_index(e));
        float* px = image.pixel(x, y);
        px[0] += c.r;
        px[1] += c.g;
        px[2] += c.b;
        px[3] += 1.0F;
        if (first) image.depth[static_cast<std::size_t>(y) * image.width + x] = entry_depth(e);
      }
    });
  }

 private:
  struct WorldLight {
    glm::dvec3 direction;
    double intensity;
  };

  // A square splat the size of the node's projected diagonal, so that
  // neighbouring nodes' splats meet: no holes, and rays stay a node wide.
  void splat_point(std::size_t i) {
    const Projected p = camera_.project(vec(scene_.points[i].position));
    // Behind the eye, or projected absurdly far off the image (or NaN).
    if (!(p.depth > 0) || !(std::abs(p.x) < 1e7 && std::abs(p.y) < 1e7)) return;
    // At most the image's size, however near the eye the point is.
    const double limit = std::max(camera_.width(), camera_.height());
    const double side = std::clamp(scene_.node_size * std::sqrt(3.0) * camera_.pixels_per_unit(p.depth) * options_.splat_scale, 1.0, limit);
    const double half = 0.5 * side;
    // The pixels whose centres the square covers (at least the one under the
    // point), clamped to the image while still in doubles.
    const auto span = [&](double centre, int size, int& first, int& last) {
      double lo = std::ceil(centre - half - 0.5), hi = std::floor(centre + half - 0.5);
      if (hi < lo) lo = hi = std::floor(centre);
      first = static_cast<int>(std::max(lo, 0.0));
      last = static_cast<int>(std::min(hi, size - 1.0));
    };
    int x0 = 0, x1 = 0, y0 = 0, y1 = 0;
    span(p.x, camera_.width(), x0, x1);
    span(p.y, camera_.height(), y0, y1);
    const Entry e = entry(static_cast<float>(p.depth), i);
    for (int y = y0; y <= y1; ++y) {
      for (int x = x0; x <= x1; ++x) keep_nearest(zbuffer_[static_cast<std::size_t>(y) * camera_.width() + x], e);
    }
  }

  Rgb base_colour(std::size_t i, bool facing) const {
    const Shading& s = options_.shading;
    if (!scene_.marks.empty() && scene_.marks[i] == Mark::Cut) return s.cut;
    if (!scene_.field.empty()) return diverging(scene_.field[i] / scene_.field_range);
    return facing ? s.front : s.back;
  }

  // Phong shading, two-sided: a normal facing away is turned round and the
  // back colour used. Singular points have no normal and are drawn unlit.
  Rgb shade(std::size_t i) const {
    const runtime::CloudPoint& point = scene_.points[i];
    const Shading& s = options_.shading;
    glm::dvec3 n = vec(point.normal);
    if ((point.flags & runtime::Singular) != 0 || glm::dot(n, n) == 0) return s.singular;
    const glm::dvec3 position = vec(point.position);
    const glm::dvec3 v = camera_.towards_eye(position);
    const bool facing = glm::dot(n, v) >= 0;
    if (!facing) n = -n;
    const Rgb base = base_colour(i, facing);
    double diffuse = 0, specular = 0;
    for (const WorldLight& light : lights_) {
      const double lambert = glm::dot(n, light.direction);
      if (lambert <= 0) continue;
      diffuse += light.intensity * lambert;
      const glm::dvec3 reflected = 2 * lambert * n - light.direction;
      specular += light.intensity * std::pow(std::max(0.0, glm::dot(reflected, v)), s.shininess);
    }
    const auto channel = [&](float c) {
      return static_cast<float>(std::min(1.0, c * (s.ambient + s.diffuse * diffuse) + s.specular * specular));
    };
    return {channel(base.r), channel(base.g), channel(base.b)};
  }

  const Scene& scene_;
  const RenderOptions& options_;
  Camera camera_;
  std::vector<std::atomic<Entry>> zbuffer_;
  std::vector<WorldLight> lights_;
};

// Sub-pixel offsets for the passes: one per cell of a grid over the pixel,
// placed at random within it (a fixed seed: the same image every run).
std::vector<std::array<double, 2>> jitter_offsets(int passes) {
  if (passes == 1) return {{0, 0}};
  const int grid = static_cast<int>(std::ceil(std::sqrt(passes)));
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> within(0, 1);
  std::vector<std::array<double, 2>> offsets;
  for (int k = 0; k < passes; ++k) {
    const int cell = k * grid * grid / passes;
    offsets.push_back({(cell % grid + within(rng)) / grid - 0.5, (cell / grid + within(rng)) / grid - 0.5});
  }
  return offsets;
}

}  // namespace

Scene scene_of(const runtime::PointCloud& cloud, const runtime::EngineOptions& engine) {
  double side = 0;
  for (std::size_t a = 0; a < 3; ++a) side = std::max(side, engine.box.hi[a] - engine.box.lo[a]);
  return {cloud.points, std::ldexp(side, -engine.depth), engine.box.lo, engine.box.hi, {}, {}, 1};
}

Image render(const Scene& scene, const RenderOptions& options) {
  if (options.antialias < 1 || options.antialias > max_antialias)
    throw std::invalid_argument("antialiasing must be from 1 to " + std::to_string(max_antialias) + " passes");
  if (scene.points.size() >= (std::size_t{1} << 32)) throw std::invalid_argument("too many points to render (at most 2^32 - 1)");
  const Camera camera(scene.box_lo, scene.box_hi, options.view);
  Image image(camera.width(), camera.height());
  image.background = options.shading.background;
  const int threads = options.threads > 0 ? options.threads : tbb::this_task_arena::max_concurrency();
  tbb::task_arena arena(threads);
  arena.execute([&] {
    const std::vector<std::array<double, 2>> offsets = jitter_offsets(options.antialias);
    for (std::size_t k = 0; k < offsets.size(); ++k) {
      Pass pass(scene, options, camera.jittered(offsets[k][0], offsets[k][1]));
      pass.splat();
      pass.accumulate(image, k == 0);
    }
  });
  const float scale = 1.0F / static_cast<float>(options.antialias);
  for (float& v : image.rgba) v *= scale;
  return image;
}

}  // namespace isocloud::render
