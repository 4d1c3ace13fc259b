// The mesh rasteriser on meshes made by hand: an octahedron seen along the
// x axis, whose faces, edges and silhouette land where the point renderer's
// camera puts them, and triangles, lines and points whose colours say what
// won each pixel.
#include <doctest/doctest.h>

#include <cmath>
#include <limits>
#include <stdexcept>

#include "isocloud/render/mesh_image.h"

using namespace isocloud;

namespace {

// The octahedron |x| + |y| + |z| = 1, counter-clockwise seen from outside,
// its normals the vertices' directions (as a mesher's gradients would be).
runtime::MeshBuffer octahedron() {
  runtime::MeshBuffer mesh;
  for (int axis = 0; axis < 3; ++axis) {
    for (float sign : {1.0F, -1.0F}) {
      std::array<float, 3> p = {0, 0, 0};
      p[axis] = sign;
      mesh.vertex({p, p, 0});
    }
  }
  // Vertex 2 axis + (sign < 0).
  for (std::uint32_t sx : {0U, 1U}) {
    for (std::uint32_t sy : {0U, 1U}) {
      for (std::uint32_t sz : {0U, 1U}) {
        const std::uint32_t x = sx, y = 2 + sy, z = 4 + sz;
        // An odd number of negative axes mirrors the octant: the winding turns.
        if ((sx + sy + sz) % 2 == 0) {
          mesh.triangle({x, y, z});
        } else {
          mesh.triangle({x, z, y});
        }
      }
    }
  }
  return mesh;
}

// Seen from +x: y to the right, z up, the box [-1, 1]^3 filling the image.
// An odd size puts the image's centre, where the octahedron's edges along
// y and z cross, at a pixel's centre.
render::MeshImageOptions side_view(bool orthographic = true) {
  render::MeshImageOptions options;
  options.view.width = options.view.height = 401;
  options.view.azimuth = 0;
  options.view.elevation = 0;
  options.view.orthographic = orthographic;
  options.box = {{-1, -1, -1}, {1, 1, 1}};
  options.supersample = 1;
  return options;
}

render::Rgb colour(const render::Image& image, int x, int y) {
  const float* p = image.pixel(x, y);
  return {p[0], p[1], p[2]};
}
float alpha(const render::Image& image, int x, int y) { return image.pixel(x, y)[3]; }
float brightness(const render::Rgb& c) { return c.r + c.g + c.b; }

// Within 0.05 a channel: a stroke's soft border lets a little through.
void check_colour(const render::Rgb& got, const render::Rgb& want) {
  CHECK(std::abs(got.r - want.r) < 0.05F);
  CHECK(std::abs(got.g - want.g) < 0.05F);
  CHECK(std::abs(got.b - want.b) < 0.05F);
}

std::uint32_t add_vertex(runtime::MeshBuffer& mesh, float x, float y, float z, std::uint8_t flags = 0) {
  mesh.vertex({{x, y, z}, {0, 0, 0}, flags});
  return static_cast<std::uint32_t>(mesh.vertices.size() - 1);
}

void add_line(runtime::MeshBuffer& mesh, std::array<float, 3> a, std::array<float, 3> b, runtime::MeshEdgeKind kind) {
  const std::uint32_t v[2] = {add_vertex(mesh, a[0], a[1], a[2], runtime::OnLine), add_vertex(mesh, b[0], b[1], b[2], runtime::OnLine)};
  mesh.line(v, kind);
}

// A triangle in the plane x = at, facing +x or -x.
void add_square_triangle(runtime::MeshBuffer& mesh, float at, bool facing_plus_x) {
  const std::uint32_t a = add_vertex(mesh, at, -0.5F, -0.5F), b = add_vertex(mesh, at, 0.5F, -0.5F), c = add_vertex(mesh, at, 0, 0.5F);
  if (facing_plus_x) {
    mesh.triangle({a, b, c});
  } else {
    mesh.triangle({a, c, b});
  }
}

}  // namespace

TEST_CASE("the mesh image of an empty mesh is the background only") {
  render::MeshImageOptions options = side_view();
  options.view.width = 64;
  options.view.height = 48;
  options.shading.background = render::parse_color("ivory");
  const render::Image image = render::draw_mesh(runtime::MeshBuffer{}, options);
  REQUIRE(image.width == 64);
  REQUIRE(image.height == 48);
  CHECK(image.background == render::parse_color("ivory"));
  for (float v : image.rgba) REQUIRE(v == 0);
  for (float d : image.depth) REQUIRE(d == std::numeric_limits<float>::infinity());
}

TEST_CASE("the mesh image covers the octahedron and nothing else") {
  const render::Image image = render::draw_mesh(octahedron(), side_view());
  CHECK(alpha(image, 200, 200) == 1);
  // The diamond |dx| + |dy| <= 0.94 * 200.5 pixels: well inside it and beyond it.
  CHECK(alpha(image, 200 + 90, 200 + 90) == 1);
  CHECK(alpha(image, 200 - 120, 200 + 40) == 1);
  CHECK(alpha(image, 200 + 110, 200 + 110) == 0);
  for (int x : {0, 400}) {
    for (int y : {0, 400}) {
      CHECK(alpha(image, x, y) == 0);
      CHECK(brightness(colour(image, x, y)) == 0);
    }
  }
  // The faces seen are the front sides, gold: red well above blue.
  const render::Rgb inside = colour(image, 260, 240);
  CHECK(inside.r > inside.b + 0.3F);
}

TEST_CASE("the mesh image is framed by the point renderer's camera") {
  for (bool orthographic : {true, false}) {
    for (int supersample : {1, 3}) {
      render::MeshImageOptions options = side_view(orthographic);
      options.supersample = supersample;
      options.view.elevation = 10;
      const render::Image image = render::draw_mesh(octahedron(), options);
      // The octahedron's top vertex: just below it covered, just above it not.
      const render::Projected top = render::Camera(options.box, options.view).project({0, 0, 1});
      const int x = static_cast<int>(top.x), y = static_cast<int>(top.y);
      CAPTURE(orthographic);
      CAPTURE(supersample);
      CHECK(alpha(image, x, y + 4) > 0.99F);
      CHECK(alpha(image, x, y - 3) == 0);
    }
  }
}

TEST_CASE("the mesh image draws triangle edges darker than the faces beside them") {
  render::MeshImageOptions options = side_view();
  const render::Image image = render::draw_mesh(octahedron(), options);
  // The edge from +x (the centre) to +y (the right) runs along row 200;
  // rows 195 and 206 are inside the faces above and below it.
  for (int x : {240, 300, 340}) {
    CAPTURE(x);
    const float edge = brightness(colour(image, x, 200));
    const float beside = std::min(brightness(colour(image, x, 195)), brightness(colour(image, x, 206)));
    CHECK(edge < 0.6F * beside);
  }
  // The edge from +x to +z runs up column 200.
  CHECK(brightness(colour(image, 200, 120)) < 0.6F * brightness(colour(image, 205, 120)));
  // Without edges, the pixels there are as bright as their neighbours.
  options.edge_opacity = 0;
  const render::Image plain = render::draw_mesh(octahedron(), options);
  CHECK(brightness(colour(plain, 300, 200)) > 0.9F * brightness(colour(plain, 300, 195)));
}

TEST_CASE("the mesh image fades out edges too short to show") {
  render::MeshImageOptions options = side_view();
  options.box = {{-100, -100, -100}, {100, 100, 100}};  // the octahedron's edges under 2 pixels long
  const render::Image edged = render::draw_mesh(octahedron(), options);
  options.edge_opacity = 0;
  const render::Image plain = render::draw_mesh(octahedron(), options);
  CHECK(alpha(plain, 200, 200) == 1);
  CHECK(edged.rgba == plain.rgba);
}

TEST_CASE("the nearer triangle wins the mesh image's depth test, in either order") {
  for (bool orthographic : {true, false}) {
    for (bool near_first : {true, false}) {
      for (bool front_near : {true, false}) {
        // The triangle at x = 0.5 is nearer the eye (at +x) than the one at
        // x = -0.5; the front-facing one is gold, the other seen from its
        // back, steelblue.
        runtime::MeshBuffer mesh;
        const float near_x = 0.5F, far_x = -0.5F;
        if (near_first) add_square_triangle(mesh, near_x, front_near);
        add_square_triangle(mesh, far_x, !front_near);
        if (!near_first) add_square_triangle(mesh, near_x, front_near);
        const render::MeshImageOptions options = side_view(orthographic);
        const render::Image image = render::draw_mesh(mesh, options);
        CAPTURE(orthographic);
        CAPTURE(near_first);
        CAPTURE(front_near);
        const render::Rgb c = colour(image, 200, 200);
        if (front_near) {
          CHECK(c.r > c.b + 0.3F);
        } else {
          CHECK(c.b > c.r + 0.1F);
        }
        const double depth = render::Camera(options.box, options.view).project({near_x, 0, 0}).depth;
        CHECK(image.depth[200 * 401 + 200] == doctest::Approx(depth).epsilon(1e-5));
      }
    }
  }
}

TEST_CASE("the mesh image draws lines, hidden behind the faces and shown on them") {
  const render::MeshImageOptions options = side_view();
  const double scale = 0.94 * 200.5;  // pixels per unit
  runtime::MeshBuffer mesh = octahedron();
  // In front: a polyline at z = 0.5, row 200.5 - 0.5 scale = 106.3.
  add_line(mesh, {1.5F, -0.8F, 0.5F}, {1.5F, 0.8F, 0.5F}, runtime::MeshEdgeKind::Line);
  // Behind, at z = 0.6 (row 87.4): hidden where the octahedron is, |y| < 0.4.
  add_line(mesh, {-1.5F, -0.9F, 0.6F}, {-1.5F, 0.9F, 0.6F}, runtime::MeshEdgeKind::Line);
  // On the surface: the edge from +x to -y, as a crossing edge, and a line
  // across the face x + y + z = 1 at z = 0.3 (row 143.96), which tilts away
  // upwards: below the line's middle the face is nearer than the line.
  add_line(mesh, {1, 0, 0}, {0, -1, 0}, runtime::MeshEdgeKind::Crossing);
  add_line(mesh, {0.6F, 0.1F, 0.3F}, {0.2F, 0.5F, 0.3F}, runtime::MeshEdgeKind::Line);
  const render::Image image = render::draw_mesh(mesh, options);
  const int front_row = static_cast<int>(200.5 - 0.5 * scale);
  check_colour(colour(image, 200, front_row), options.line);
  CHECK(alpha(image, 200, front_row) == 1);
  CHECK(alpha(image, 200 + static_cast<int>(0.95 * scale), front_row) == 0);  // past the line's end, and the octahedron's
  // About 2 pixels wide: not 3 rows off (column 210, off the octahedron's edge up column 200).
  check_colour(colour(image, 210, front_row), options.line);
  CHECK(brightness(colour(image, 210, front_row + 3)) > brightness(options.line) + 0.5F);
  CHECK(brightness(colour(image, 210, front_row - 3)) > brightness(options.line) + 0.5F);
  const int back_row = static_cast<int>(200.5 - 0.6 * scale);
  CHECK(colour(image, 210, back_row).g > 0.3F);  // gold: the octahedron in front
  check_colour(colour(image, 200 + static_cast<int>(0.7 * scale), back_row), options.line);
  check_colour(colour(image, 200 - 60, 200), options.crossing);
  const int across = 200 + static_cast<int>(0.3 * scale);
  check_colour(colour(image, across, 143), options.line);
  check_colour(colour(image, across, 144), options.line);
  CHECK(colour(image, across, 147).g > 0.3F);
}

TEST_CASE("the mesh image draws isolated points as discs") {
  runtime::MeshBuffer mesh;
  mesh.point(add_vertex(mesh, 0, 0, 0, runtime::IsolatedPoint));
  mesh.point(add_vertex(mesh, 0, 0.5F, 0, runtime::IsolatedPoint));
  const render::MeshImageOptions options = side_view();
  const render::Image image = render::draw_mesh(mesh, options);
  check_colour(colour(image, 200, 200), options.point);
  CHECK(alpha(image, 200, 200) == 1);
  CHECK(alpha(image, 201, 201) == 1);
  CHECK(alpha(image, 205, 200) == 0);
  CHECK(alpha(image, 200 + static_cast<int>(0.5 * 0.94 * 200.5), 200) == 1);
}

TEST_CASE("supersampling the mesh image softens the silhouette") {
  const auto fractional = [](const render::Image& image) {
    int n = 0;
    for (std::size_t i = 3; i < image.rgba.size(); i += 4) n += image.rgba[i] > 0 && image.rgba[i] < 1;
    return n;
  };
  render::MeshImageOptions options = side_view();
  CHECK(fractional(render::draw_mesh(octahedron(), options)) == 0);
  options.supersample = 2;
  CHECK(fractional(render::draw_mesh(octahedron(), options)) > 400);  // about two a row along the outline
}

TEST_CASE("the mesh image clips faces at the eye, seen from inside the octahedron") {
  // The eye inside, looking along +y: the faces through +x, -x, +z and -z
  // reach behind it, and must be cut, not dropped nor projected through
  // the eye. Every ray meets the octahedron's inside, its back side.
  render::MeshImageOptions options = side_view(false);
  options.view.width = options.view.height = 101;
  options.view.look_from = {0.3, 0, 0.1};
  options.view.look_at = {0.3, 1, 0.1};
  options.view.fov = 100;
  const render::Image image = render::draw_mesh(octahedron(), options);
  for (int y = 0; y < image.height; ++y) {
    for (int x = 0; x < image.width; ++x) {
      CAPTURE(x);
      CAPTURE(y);
      REQUIRE(alpha(image, x, y) == 1);
      const render::Rgb c = colour(image, x, y);
      REQUIRE(c.b > c.r);
    }
  }
}

TEST_CASE("the mesh image's framed box is the one the point renderer frames") {
  const runtime::MeshBuffer mesh = octahedron();
  const runtime::Box engine{{-2, -2, -2}, {2, 2, 2}};
  const runtime::Box points = render::framed_box(mesh, engine, 4, render::Framing::Points);
  for (std::size_t a = 0; a < 3; ++a) {
    CHECK(points.lo[a] == -1.125);  // half a node of side 4 / 2^4 beyond the vertices
    CHECK(points.hi[a] == 1.125);
  }
  CHECK(render::framed_box(mesh, engine, 4, render::Framing::Box) == engine);
  CHECK(render::framed_box(runtime::MeshBuffer{}, engine, 4, render::Framing::Points) == engine);
}

TEST_CASE("the mesh image refuses bad options and meshes") {
  render::MeshImageOptions options = side_view();
  options.supersample = 0;
  CHECK_THROWS_AS(render::draw_mesh(octahedron(), options), std::invalid_argument);
  options = side_view();
  options.edge_width = -1;
  CHECK_THROWS_AS(render::draw_mesh(octahedron(), options), std::invalid_argument);
  runtime::MeshBuffer mesh = octahedron();
  mesh.triangle({0, 1, 6});
  CHECK_THROWS_AS(render::draw_mesh(mesh, side_view()), std::invalid_argument);
  mesh = octahedron();
  mesh.point(6);
  CHECK_THROWS_AS(render::draw_mesh(mesh, side_view()), std::invalid_argument);
}
