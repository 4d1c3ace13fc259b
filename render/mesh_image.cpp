#include "isocloud/render/mesh_image.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <glm/geometric.hpp>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

namespace isocloud::render {

namespace {

constexpr float no_depth = std::numeric_limits<float>::infinity();
// About the sample rows of a band: a band's samples stay in a core's cache
// while its faces are filled, and enough bands keep every core busy.
constexpr int band_samples = 32;

// A vertex as the rasteriser sees it: where it lands, in samples, and what
// its faces interpolate.
struct Corner {
  glm::vec3 position;  // object space
  glm::vec3 normal;    // 0 where the mesh has none
  float x, y;          // samples, y downwards
  float depth;         // along the view direction
};

// A triangle to fill; bit k of `edges` says that the edge opposite corner k
// is one of the mesh's, to be drawn (clipping at the near plane makes edges
// that are not).
struct Face {
  std::array<std::uint32_t, 3> corners;
  std::uint8_t edges;
};

// A capsule drawn unlit over the faces: a segment of a polyline, or an
// isolated point (both ends the same corner), a disc.
struct Stroke {
  std::uint32_t a, b;
  float half_width;  // samples
  Rgb colour;
};

// What the bands share.
struct Setup {
  const MeshImageOptions& options;
  Camera camera;  // at the samples' resolution
  Lighting lighting;
  bool perspective;
  double near;  // the least depth drawn
  int scale;    // samples per pixel side
};

glm::vec3 vec(const std::array<float, 3>& v) { return {v[0], v[1], v[2]}; }
glm::dvec3 dvec(const glm::vec3& v) { return {v.x, v.y, v.z}; }
// Where it projects counts only in front of the eye: a corner behind it is
// cut off (and at the eye, it projects to infinity).
bool finite(const Corner& c) { return std::isfinite(c.position.x) && std::isfinite(c.position.y) && std::isfinite(c.position.z); }

Corner corner_at(const Camera& camera, const glm::vec3& position, const glm::vec3& normal) {
  const Projected p = camera.project(dvec(position));
  return {position, normal, static_cast<float>(p.x), static_cast<float>(p.y), static_cast<float>(p.depth)};
}

// ---- The scene: corners, faces and strokes in sample space.

class Scene {
 public:
  Scene(const runtime::MeshBuffer& mesh, const Setup& setup) : setup_(setup) {
    project(mesh);
    faces_.reserve(mesh.triangles.size());
    for (const auto& t : mesh.triangles) add_face(t);
    for (const runtime::MeshBuffer::Line& line : mesh.lines) add_line(line);
    const float point = static_cast<float>(0.5 * setup.options.point_diameter * setup.scale);
    for (std::uint32_t v : mesh.points) add_stroke(v, v, point, setup.options.point);
  }

  const std::vector<Corner>& corners() const { return corners_; }
  const std::vector<Face>& faces() const { return faces_; }
  const std::vector<Stroke>& strokes() const { return strokes_; }

 private:
  void project(const runtime::MeshBuffer& mesh) {
    corners_.resize(mesh.vertices.size());
    tbb::parallel_for(std::size_t{0}, mesh.vertices.size(), [&](std::size_t i) {
      const runtime::MeshVertex& v = mesh.vertices[i];
      corners_[i] = corner_at(setup_.camera, vec(v.position), vec(v.normal));
    });
  }

  bool in_front(std::uint32_t c) const { return corners_[c].depth >= setup_.near; }

  void add_face(const std::array<std::uint32_t, 3>& t) {
    if (!(finite(corners_[t[0]]) && finite(corners_[t[1]]) && finite(corners_[t[2]]))) return;
    if (in_front(t[0]) && in_front(t[1]) && in_front(t[2])) {
      faces_.push_back({t, 7});
    } else {
      clip_face(t);
    }
  }

  // A new corner where the segment a-b meets the near plane: in object
  // space, where interpolating is exact, and from the lesser index, so that
  // the two faces of an edge cut it at the same point.
  std::uint32_t crossing(std::uint32_t a, std::uint32_t b) {
    const Corner &p = corners_[std::min(a, b)], &q = corners_[std::max(a, b)];
    const float t = static_cast<float>((setup_.near - p.depth) / (q.depth - p.depth));
    corners_.push_back(corner_at(setup_.camera, p.position + t * (q.position - p.position), p.normal + t * (q.normal - p.normal)));
    return static_cast<std::uint32_t>(corners_.size() - 1);
  }

  // The part of a face in front of the near plane (an eye inside the box,
  // or things behind it), fanned into triangles. Each polygon corner notes
  // whether the edge leaving it is the mesh's.
  void clip_face(const std::array<std::uint32_t, 3>& t) {
    std::vector<std::pair<std::uint32_t, bool>> polygon;
    for (std::size_t k = 0; k < 3; ++k) {
      const std::uint32_t a = t[k], b = t[(k + 1) % 3];
      if (in_front(a)) polygon.push_back({a, true});
      if (in_front(a) != in_front(b)) polygon.push_back({crossing(a, b), !in_front(b)});
    }
    for (std::size_t i = 1; i + 1 < polygon.size(); ++i) {
      const bool last = i + 2 == polygon.size();
      const auto edges = static_cast<std::uint8_t>((polygon[i].second ? 1 : 0) | (last && polygon[i + 1].second ? 2 : 0) |
                                                   (i == 1 && polygon[0].second ? 4 : 0));
      faces_.push_back({{polygon[0].first, polygon[i].first, polygon[i + 1].first}, edges});
    }
  }

  void add_line(const runtime::MeshBuffer::Line& line) {
    const bool crossing_edge = line.kind == runtime::MeshEdgeKind::Crossing;
    const MeshImageOptions& o = setup_.options;
    const float half = static_cast<float>(0.5 * (crossing_edge ? o.crossing_width : o.line_width) * setup_.scale);
    for (std::size_t k = 0; k + 1 < line.vertices.size(); ++k)
      add_stroke(line.vertices[k], line.vertices[k + 1], half, crossing_edge ? o.crossing : o.line);
  }

  void add_stroke(std::uint32_t a, std::uint32_t b, float half_width, const Rgb& colour) {
    if (!(finite(corners_[a]) && finite(corners_[b]))) return;
    if (!in_front(a) && !in_front(b)) return;
    if (!in_front(a)) a = crossing(a, b);
    if (!in_front(b)) b = crossing(a, b);
    strokes_.push_back({a, b, half_width, colour});
  }

  const Setup& setup_;
  std::vector<Corner> corners_;
  std::vector<Face> faces_;
  std::vector<Stroke> strokes_;
};

// ---- Binning: which faces and strokes each band of sample rows meets.

struct RowSpan {
  int first, last;  // sample rows whose centres the shape may reach; first > last: none
};

RowSpan rows_of(double lo, double hi, int height) {
  const double first = std::max(std::ceil(lo - 0.5), 0.0), last = std::min(std::floor(hi - 0.5), height - 1.0);
  if (!(first <= last)) return {1, 0};
  return {static_cast<int>(first), static_cast<int>(last)};
}

// Items by band of `rows` sample rows, in their order (so that the picture
// does not depend on the threads): band b's are items[start[b]] to
// items[start[b + 1]].
class Bins {
 public:
  Bins(std::span<const RowSpan> spans, int bands, int rows) : start_(static_cast<std::size_t>(bands) + 1, 0) {
    for (const RowSpan& s : spans)
      for (int b = s.first / rows; s.first <= s.last && b <= s.last / rows; ++b) ++start_[b + 1];
    for (int b = 0; b < bands; ++b) start_[b + 1] += start_[b];
    items_.resize(start_.back());
    std::vector<std::size_t> next(start_.begin(), start_.end() - 1);
    for (std::size_t i = 0; i < spans.size(); ++i)
      for (int b = spans[i].first / rows; spans[i].first <= spans[i].last && b <= spans[i].last / rows; ++b)
        items_[next[b]++] = static_cast<std::uint32_t>(i);
  }

  std::span<const std::uint32_t> band(int b) const {
    return std::span(items_).subspan(start_[b], start_[b + 1] - start_[b]);
  }

 private:
  std::vector<std::size_t> start_;
  std::vector<std::uint32_t> items_;
};

std::vector<RowSpan> face_rows(const Scene& scene, int height) {
  std::vector<RowSpan> spans(scene.faces().size());
  tbb::parallel_for(std::size_t{0}, spans.size(), [&](std::size_t i) {
    const auto& c = scene.faces()[i].corners;
    const float y0 = scene.corners()[c[0]].y, y1 = scene.corners()[c[1]].y, y2 = scene.corners()[c[2]].y;
    spans[i] = rows_of(std::min({y0, y1, y2}), std::max({y0, y1, y2}), height);
  });
  return spans;
}

std::vector<RowSpan> stroke_rows(const Scene& scene, int height) {
  std::vector<RowSpan> spans;
  for (const Stroke& s : scene.strokes()) {
    const float ya = scene.corners()[s.a].y, yb = scene.corners()[s.b].y;
    spans.push_back(rows_of(std::min(ya, yb) - s.half_width - 1.0, std::max(ya, yb) + s.half_width + 1.0, height));
  }
  return spans;
}

// ---- Filling a band.

// The edge function of the segment p-q, E(s) = (b - a) x (s - a) with a the
// lesser end, whichever end a face names first: two faces sharing the edge
// then test the samples on it alike, one each side, and leave no crack.
struct EdgeFunction {
  double ox, oy, dx, dy;
  EdgeFunction(const Corner& p, const Corner& q) {
    const bool ordered = p.x < q.x || (p.x == q.x && p.y < q.y);
    const Corner &a = ordered ? p : q, &b = ordered ? q : p;
    ox = a.x, oy = a.y, dx = double{b.x} - a.x, dy = double{b.y} - a.y;
  }
  double operator()(double x, double y) const { return dx * (y - oy) - dy * (x - ox); }
};

double clamp01(double t) { return std::clamp(t, 0.0, 1.0); }

Rgb mix(const Rgb& a, const Rgb& b, double t) {
  const auto f = static_cast<float>(t);
  return {a.r + f * (b.r - a.r), a.g + f * (b.g - a.g), a.b + f * (b.b - a.b)};
}

// One face set up for filling: its edge functions, their values at the
// opposite corners (so that a sample's barycentric coordinates are ratios),
// and what its samples interpolate.
struct FaceFill {
  std::array<EdgeFunction, 3> edge;  // edge k is opposite corner k
  std::array<double, 3> at_corner{}, inverse_at_corner{};
  std::array<double, 3> height{};      // samples from corner k to edge k's line
  std::array<double, 3> edge_alpha{};  // edge k's opacity, faded by its length; 0 where not drawn
  std::array<double, 3> depth{}, inverse_depth{};
  std::array<glm::dvec3, 3> position{}, normal{};
  bool front_seen = false;  // the eye is on the side the winding (counter-clockwise from f > 0) calls the front
  double x0 = 0, x1 = 0, y0 = 0, y1 = 0;
};

class Band {
 public:
  Band(const Setup& setup, const Scene& scene) : setup_(setup), scene_(scene) {}

  void start(int first_row, int rows, int width) {
    first_ = first_row, rows_ = rows, width_ = width;
    depth_.assign(static_cast<std::size_t>(rows) * width, no_depth);
    colour_.assign(4 * static_cast<std::size_t>(rows) * width, 0.0F);
  }

  void fill(const Face& face) {
    const std::optional<FaceFill> f = set_up(face);
    if (!f) return;
    const Window w = window(f->x0, f->x1, f->y0, f->y1);
    for (int y = w.y0; y <= w.y1; ++y)
      for (int x = w.x0; x <= w.x1; ++x) fill_sample(*f, x, y);
  }

  void stroke(const Stroke& s) {
    const Corner &a = scene_.corners()[s.a], &b = scene_.corners()[s.b];
    const double reach = s.half_width + 1.0;
    const Window w = window(std::min(a.x, b.x) - reach, std::max(a.x, b.x) + reach, std::min(a.y, b.y) - reach,
                            std::max(a.y, b.y) + reach);
    for (int y = w.y0; y <= w.y1; ++y)
      for (int x = w.x0; x <= w.x1; ++x) stroke_sample(s, a, b, x, y);
  }

  // The band's samples box-filtered into the image's pixels; the depth is
  // the nearest sample's.
  void resolve(Image& image) const {
    const int n = setup_.scale;
    const float weight = 1.0F / static_cast<float>(n * n);
    for (int py = first_ / n; py < (first_ + rows_) / n; ++py) {
      for (int px = 0; px < image.width; ++px) {
        float sum[4] = {0, 0, 0, 0}, nearest = no_depth;
        for (int sy = py * n - first_; sy < (py + 1) * n - first_; ++sy) {
          for (int sx = px * n; sx < (px + 1) * n; ++sx) {
            const std::size_t at = static_cast<std::size_t>(sy) * width_ + sx;
            for (int c = 0; c < 4; ++c) sum[c] += colour_[4 * at + c];
            nearest = std::min(nearest, depth_[at]);
          }
        }
        float* out = image.pixel(px, py);
        for (int c = 0; c < 4; ++c) out[c] = sum[c] * weight;
        image.depth[static_cast<std::size_t>(py) * image.width + px] = nearest;
      }
    }
  }

 private:
  // The band's samples whose centres lie in [x0, x1] x [y0, y1], clamped
  // while still in doubles: a corner near the eye projects far off the image.
  struct Window {
    int x0, x1, y0, y1;
  };
  Window window(double x0, double x1, double y0, double y1) const {
    // First ones past the last, last ones before the first where none is in.
    const auto first = [](double v, int lo, int hi) { return static_cast<int>(std::clamp(std::ceil(v - 0.5), lo + 0.0, hi + 1.0)); };
    const auto last = [](double v, int lo, int hi) { return static_cast<int>(std::clamp(std::floor(v - 0.5), lo - 1.0, hi + 0.0)); };
    const int top = first_, bottom = first_ + rows_ - 1;
    return {first(x0, 0, width_ - 1), last(x1, 0, width_ - 1), first(y0, top, bottom), last(y1, top, bottom)};
  }

  std::optional<FaceFill> set_up(const Face& face) const {
    const std::array<const Corner*, 3> k = {&scene_.corners()[face.corners[0]], &scene_.corners()[face.corners[1]],
                                            &scene_.corners()[face.corners[2]]};
    FaceFill f{.edge = {EdgeFunction(*k[1], *k[2]), EdgeFunction(*k[2], *k[0]), EdgeFunction(*k[0], *k[1])}};
    for (int i = 0; i < 3; ++i) {
      f.at_corner[i] = f.edge[i](k[i]->x, k[i]->y);
      if (!(std::abs(f.at_corner[i]) > 0)) return std::nullopt;  // degenerate on screen: nothing to fill
      f.inverse_at_corner[i] = 1 / f.at_corner[i];
    }
    for (int i = 0; i < 3; ++i) {
      f.position[i] = dvec(k[i]->position);
      f.depth[i] = k[i]->depth;
      f.inverse_depth[i] = 1 / f.depth[i];
    }
    const glm::dvec3 face_normal = glm::cross(f.position[1] - f.position[0], f.position[2] - f.position[0]);
    const double area = glm::length(face_normal);
    const glm::dvec3 unit = area > 0 ? face_normal / area : glm::dvec3(0, 0, 0);
    f.front_seen = glm::dot(face_normal, setup_.camera.towards_eye(f.position[0])) >= 0;
    for (int i = 0; i < 3; ++i) {
      const glm::dvec3 n = dvec(k[i]->normal);
      f.normal[i] = glm::dot(n, n) > 0 ? n : unit;  // no normal (a singular vertex): the face's
      set_up_edge(f, i, (face.edges & (1U << i)) != 0);
    }
    f.x0 = std::min({k[0]->x, k[1]->x, k[2]->x}), f.x1 = std::max({k[0]->x, k[1]->x, k[2]->x});
    f.y0 = std::min({k[0]->y, k[1]->y, k[2]->y}), f.y1 = std::max({k[0]->y, k[1]->y, k[2]->y});
    return f;
  }

  void set_up_edge(FaceFill& f, int i, bool drawn) const {
    const MeshImageOptions& o = setup_.options;
    const double length = std::hypot(f.edge[i].dx, f.edge[i].dy);
    f.height[i] = std::abs(f.at_corner[i]) / length;
    const double pixels = length / setup_.scale;
    const double fade = o.edge_fade_to > o.edge_fade_from ? clamp01((pixels - o.edge_fade_from) / (o.edge_fade_to - o.edge_fade_from))
                                                          : (pixels >= o.edge_fade_to ? 1.0 : 0.0);
    f.edge_alpha[i] = drawn ? o.edge_opacity * fade : 0;
  }

  void fill_sample(const FaceFill& f, int x, int y) {
    const double sx = x + 0.5, sy = y + 0.5;
    std::array<double, 3> b;
    for (int i = 0; i < 3; ++i) {
      b[i] = f.edge[i](sx, sy) * f.inverse_at_corner[i];
      if (b[i] < 0) return;
    }
    // Screen-space weights are the depth's in parallel projection; in
    // perspective 1/depth is what varies linearly on the screen.
    std::array<double, 3> w = b;
    double depth = b[0] * f.depth[0] + b[1] * f.depth[1] + b[2] * f.depth[2];
    if (setup_.perspective) {
      const double inverse = b[0] * f.inverse_depth[0] + b[1] * f.inverse_depth[1] + b[2] * f.inverse_depth[2];
      depth = 1 / inverse;
      for (int i = 0; i < 3; ++i) w[i] = b[i] * f.inverse_depth[i] * depth;
    }
    const std::size_t at = index(x, y);
    if (!(depth < depth_[at])) return;
    depth_[at] = static_cast<float>(depth);
    put(at, with_edges(f, b, shade(f, w)), 1);
  }

  // Two-sided, as the point renderer lights its points, with normals
  // interpolated so that a coarse mesh's light stays smooth.
  Rgb shade(const FaceFill& f, const std::array<double, 3>& w) const {
    const glm::dvec3 p = w[0] * f.position[0] + w[1] * f.position[1] + w[2] * f.position[2];
    glm::dvec3 n = w[0] * f.normal[0] + w[1] * f.normal[1] + w[2] * f.normal[2];
    const double length = glm::length(n);
    if (!(length > 0)) return setup_.options.shading.singular;
    n /= f.front_seen ? length : -length;
    const Shading& s = setup_.options.shading;
    return setup_.lighting.lit(f.front_seen ? s.front : s.back, n, setup_.camera.towards_eye(p));
  }

  // The mesh's edges, a line edge_width pixels wide centred on each, its
  // border a sample's width soft.
  Rgb with_edges(const FaceFill& f, const std::array<double, 3>& b, const Rgb& colour) const {
    const double half = 0.5 * setup_.options.edge_width * setup_.scale;
    double alpha = 0;
    for (int i = 0; i < 3; ++i) {
      if (f.edge_alpha[i] > 0) alpha = std::max(alpha, f.edge_alpha[i] * clamp01(half + 0.5 - b[i] * f.height[i]));
    }
    return alpha > 0 ? mix(colour, setup_.options.edge, alpha) : colour;
  }

  // Strokes win over faces up to a little in front of them (their width
  // and a pixel, in object space), so that a line on the surface shows
  // whole, and one behind it stays hidden.
  void stroke_sample(const Stroke& s, const Corner& a, const Corner& b, int x, int y) {
    const double sx = x + 0.5, sy = y + 0.5, dx = double{b.x} - a.x, dy = double{b.y} - a.y;
    const double length2 = dx * dx + dy * dy;
    const double t = length2 > 0 ? clamp01(((sx - a.x) * dx + (sy - a.y) * dy) / length2) : 0;
    const double alpha = clamp01(s.half_width + 0.5 - std::hypot(sx - (a.x + t * dx), sy - (a.y + t * dy)));
    if (alpha <= 0) return;
    const double depth = setup_.perspective ? 1 / ((1 - t) / a.depth + t / b.depth) : (1 - t) * a.depth + t * b.depth;
    const double slack = (double{s.half_width} + setup_.scale) / setup_.camera.pixels_per_unit(depth);
    const std::size_t at = index(x, y);
    if (!(depth - slack < depth_[at])) return;
    if (alpha >= 0.5) depth_[at] = std::min(depth_[at], static_cast<float>(depth));
    blend(at, s.colour, alpha);
  }

  std::size_t index(int x, int y) const { return static_cast<std::size_t>(y - first_) * width_ + x; }

  void put(std::size_t at, const Rgb& c, float coverage) {
    float* out = &colour_[4 * at];
    out[0] = c.r, out[1] = c.g, out[2] = c.b, out[3] = coverage;
  }

  // Premultiplied: the colour over what the sample held.
  void blend(std::size_t at, const Rgb& c, double alpha) {
    float* out = &colour_[4 * at];
    const auto a = static_cast<float>(alpha);
    out[0] += a * (c.r - out[0]), out[1] += a * (c.g - out[1]), out[2] += a * (c.b - out[2]), out[3] += a * (1 - out[3]);
  }

  const Setup& setup_;
  const Scene& scene_;
  int first_ = 0, rows_ = 0, width_ = 0;
  std::vector<float> depth_, colour_;
};

// ---- Checks.

void check_width(double w, const char* what) {
  if (!(std::isfinite(w) && w >= 0)) throw std::invalid_argument(std::string("the ") + what + " must be finite and not negative");
}

void check_options(const MeshImageOptions& o) {
  if (o.supersample < 1 || o.supersample > max_mesh_supersample)
    throw std::invalid_argument("supersampling must be from 1 to " + std::to_string(max_mesh_supersample) + " samples a side");
  check_width(o.edge_width, "edge width");
  check_width(o.line_width, "line width");
  check_width(o.crossing_width, "crossing edge width");
  check_width(o.point_diameter, "point diameter");
  check_width(o.edge_fade_from, "edge fading length");
  check_width(o.edge_fade_to, "edge fading length");
  if (!(o.edge_opacity >= 0 && o.edge_opacity <= 1)) throw std::invalid_argument("the edge opacity must be in [0, 1]");
}

void check_indices(const runtime::MeshBuffer& mesh) {
  const std::size_t n = mesh.vertices.size();
  // Clipping at the eye adds up to two corners a triangle or segment, and a face a triangle.
  std::size_t corners = n + 2 * mesh.triangles.size();
  for (const auto& line : mesh.lines) corners += 2 * line.vertices.size();
  if (corners >= (std::size_t{1} << 32) || 2 * mesh.triangles.size() >= (std::size_t{1} << 32))
    throw std::invalid_argument("too large a mesh to draw (its vertices, twice its triangles and twice its lines' vertices must be under 2^32)");
  const auto bad = [n](std::uint32_t v) { return v >= n; };
  bool out = false;
  for (const auto& t : mesh.triangles) out = out || bad(t[0]) || bad(t[1]) || bad(t[2]);
  for (const auto& line : mesh.lines) out = out || std::any_of(line.vertices.begin(), line.vertices.end(), bad);
  out = out || std::any_of(mesh.points.begin(), mesh.points.end(), bad);
  if (out) throw std::invalid_argument("the mesh names a vertex it does not have");
}

// The camera at the samples' resolution: fitting scales with the image, so
// it frames the box exactly as the picture's camera does.
Camera sample_camera(const MeshImageOptions& options) {
  ViewOptions view = options.view;
  view.width *= options.supersample;
  view.height *= options.supersample;
  return Camera(options.box, view);
}

double near_depth(const runtime::Box& box) {
  const double radius = 0.5 * std::hypot(box.hi[0] - box.lo[0], box.hi[1] - box.lo[1], box.hi[2] - box.lo[2]);
  return radius > 0 ? 1e-4 * radius : std::numeric_limits<double>::min();
}

Image draw(const runtime::MeshBuffer& mesh, const Setup& setup) {
  const int width = setup.camera.width(), height = setup.camera.height();
  const Scene scene(mesh, setup);
  // Whole pixels a band, for each to resolve its own.
  const int rows = setup.scale * std::max(1, band_samples / setup.scale);
  const int bands = (height + rows - 1) / rows;
  const Bins faces(face_rows(scene, height), bands, rows), strokes(stroke_rows(scene, height), bands, rows);
  Image image = empty_image(setup.options.view.width, setup.options.view.height);
  image.background = setup.options.shading.background;
  tbb::enumerable_thread_specific<Band> workers([&] { return Band(setup, scene); });
  tbb::parallel_for(0, bands, [&](int b) {
    Band& band = workers.local();
    band.start(b * rows, std::min(rows, height - b * rows), width);
    for (std::uint32_t i : faces.band(b)) band.fill(scene.faces()[i]);
    for (std::uint32_t i : strokes.band(b)) band.stroke(scene.strokes()[i]);
    band.resolve(image);
  });
  return image;
}

}  // namespace

Image draw_mesh(const runtime::MeshBuffer& mesh, const MeshImageOptions& options) {
  check_options(options);
  check_indices(mesh);
  const int threads = options.threads > 0 ? options.threads : tbb::this_task_arena::max_concurrency();
  tbb::task_arena arena(threads);
  return arena.execute([&] {
    const Camera camera = sample_camera(options);
    const Setup setup{options, camera, Lighting(options.shading, camera), !options.view.orthographic,
                      near_depth(options.box), options.supersample};
    return draw(mesh, setup);
  });
}

runtime::Box framed_box(const runtime::MeshBuffer& mesh, const runtime::Box& engine_box, int depth, Framing framing) {
  if (framing == Framing::Box) return engine_box;
  double side = 0;
  for (std::size_t a = 0; a < 3; ++a) side = std::max(side, engine_box.hi[a] - engine_box.lo[a]);
  const double half = 0.5 * std::ldexp(side, -depth);
  constexpr double inf = std::numeric_limits<double>::infinity();
  runtime::Box box{{inf, inf, inf}, {-inf, -inf, -inf}};
  for (const runtime::MeshVertex& v : mesh.vertices) {
    if (!(std::isfinite(v.position[0]) && std::isfinite(v.position[1]) && std::isfinite(v.position[2]))) continue;
    for (std::size_t a = 0; a < 3; ++a) {
      box.lo[a] = std::min(box.lo[a], v.position[a] - half);
      box.hi[a] = std::max(box.hi[a], v.position[a] + half);
    }
  }
  return box.lo[0] <= box.hi[0] ? box : engine_box;
}

}  // namespace isocloud::render
