// The engine on generated families of hard surfaces (issue 14): sheets that
// touch, narrow cones, sheets crossing along lines (on the lattice and off
// it), and high-degree products and sums. Each family is drawn at random
// from a fixed seed; the oracles are the surfaces' own parametrisations and
// the interpreter, never the engine's kernels.
#include <doctest/doctest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>
#include <set>
#include <string>

#include "isocloud/ir/interpreter.h"
#include "isocloud/parser/parser.h"
#include "isocloud/runtime/engine.h"
#include "isocloud/runtime/surface_compiler.h"
#include "support/cloud_queries.h"

using namespace isocloud;
using testing::Vec3;

namespace {

constexpr double pi = std::numbers::pi;

struct Surface {
  ir::Graph graph;
  ir::NodeId root;
  explicit Surface(const std::string& formula) : root(parser::parse_formula(graph, parser::make_source("test", formula))) {}
  double operator()(const Vec3& p) const { return ir::evaluate(graph, root, p[0], p[1], p[2]); }
};

runtime::PointCloud run(Surface& s, int depth, runtime::ExclusionTest test = runtime::ExclusionTest::MeanValue) {
  runtime::EngineOptions options;
  options.depth = depth;
  return runtime::generate(runtime::compile_surface(s.graph, s.root, test), options);
}

double node_width(int depth) { return 2.0 / std::ldexp(1.0, depth); }  // of the box [-1, 1]^3

std::string number(double v) {
  char text[40];
  std::snprintf(text, sizeof text, "(%.17g)", v);
  return text;
}

Vec3 add(const Vec3& a, const Vec3& b, double s = 1) { return {a[0] + s * b[0], a[1] + s * b[1], a[2] + s * b[2]}; }
double dot(const Vec3& a, const Vec3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
Vec3 cross(const Vec3& a, const Vec3& b) { return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]}; }
Vec3 unit(const Vec3& a) {
  const double n = std::sqrt(dot(a, a));
  return {a[0] / n, a[1] / n, a[2] / n};
}

Vec3 random_unit(std::mt19937& rng) {
  std::normal_distribution<double> g;
  return unit({g(rng), g(rng), g(rng)});
}

// A random frame: rows e0, e1, e2, orthonormal.
std::array<Vec3, 3> random_frame(std::mt19937& rng) {
  const Vec3 e0 = random_unit(rng);
  const Vec3 e1 = unit(cross(e0, random_unit(rng)));
  return {e0, e1, cross(e0, e1)};
}

// The formula of coordinate k of p in the frame centred at c: e_k . (p - c).
std::string local(const std::array<Vec3, 3>& frame, const Vec3& c, int k) {
  const Vec3& e = frame[static_cast<std::size_t>(k)];
  return "(" + number(e[0]) + "*(x-" + number(c[0]) + ")+" + number(e[1]) + "*(y-" + number(c[1]) + ")+" + number(e[2]) +
         "*(z-" + number(c[2]) + "))";
}

Vec3 from_local(const std::array<Vec3, 3>& frame, const Vec3& c, const Vec3& u) {
  Vec3 p = c;
  for (std::size_t k = 0; k < 3; ++k) p = add(p, frame[k], u[k]);
  return p;
}

bool inside_box(const Vec3& p, double margin) {
  for (double v : p) {
    if (std::fabs(v) > 1 - margin) return false;
  }
  return true;
}

// Two sheets touching along a curve, in local coordinates (u, v, w): the
// formula (a product) and points of each sheet, with their distance along
// the sheet from the touching curve.
struct TouchingPair {
  std::string name;
  std::string formula;
  std::vector<Vec3> samples;  // world coordinates
};

// A torus (radii R, r, axis w) times the plane w = r tangent to its top
// circle, or times the cylinder of radius R + r tangent to its equator.
TouchingPair torus_pair(std::mt19937& rng, bool with_plane, double h) {
  std::uniform_real_distribution<double> big(0.4, 0.55), small(0.15, 0.3), shift(-0.05, 0.05);
  const double R = big(rng), r = small(rng);
  const Vec3 c{shift(rng), shift(rng), shift(rng)};
  const auto frame = random_frame(rng);
  const std::string u = local(frame, c, 0), v = local(frame, c, 1), w = local(frame, c, 2);
  const std::string torus = "((" + u + "^2+" + v + "^2+" + w + "^2+" + number(R * R - r * r) + ")^2-" + number(4 * R * R) +
                            "*(" + u + "^2+" + v + "^2))";
  const std::string other = with_plane ? "(" + w + "-" + number(r) + ")" : "(" + u + "^2+" + v + "^2-" + number((R + r) * (R + r)) + ")";
  TouchingPair pair{with_plane ? "torus and its tangent plane" : "torus and its tangent cylinder", torus + "*" + other, {}};
  const double touch = with_plane ? pi / 2 : 0;  // the tube angle of the touching circle
  for (int a = 0; a < 90; ++a) {
    const double phi = 2 * pi * a / 90, cp = std::cos(phi), sp = std::sin(phi);
    for (double s = -20 * h; s <= 20 * h; s += 0.5 * h) {
      const double theta = touch + s / r;  // along the tube
      const double rho = R + r * std::cos(theta);
      pair.samples.push_back(from_local(frame, c, {rho * cp, rho * sp, r * std::sin(theta)}));
      if (with_plane) {
        pair.samples.push_back(from_local(frame, c, {(R + s) * cp, (R + s) * sp, r}));
      } else {
        pair.samples.push_back(from_local(frame, c, {(R + r) * cp, (R + r) * sp, s}));
      }
    }
  }
  return pair;
}

// A sphere of radius q times the cylinder of radius q about its axis w,
// tangent along its equator.
TouchingPair sphere_pair(std::mt19937& rng, double h) {
  std::uniform_real_distribution<double> radius(0.4, 0.7), shift(-0.05, 0.05);
  const double q = radius(rng);
  const Vec3 c{shift(rng), shift(rng), shift(rng)};
  const auto frame = random_frame(rng);
  const std::string u = local(frame, c, 0), v = local(frame, c, 1), w = local(frame, c, 2);
  TouchingPair pair{"sphere and its tangent cylinder",
                    "(" + u + "^2+" + v + "^2+" + w + "^2-" + number(q * q) + ")*(" + u + "^2+" + v + "^2-" + number(q * q) + ")", {}};
  for (int a = 0; a < 120; ++a) {
    const double phi = 2 * pi * a / 120, cp = std::cos(phi), sp = std::sin(phi);
    for (double s = -20 * h; s <= 20 * h; s += 0.5 * h) {
      const double latitude = s / q;
      pair.samples.push_back(from_local(frame, c, {q * std::cos(latitude) * cp, q * std::cos(latitude) * sp, q * std::sin(latitude)}));
      pair.samples.push_back(from_local(frame, c, {q * cp, q * sp, s}));
    }
  }
  return pair;
}

}  // namespace

TEST_CASE("property: sheets that touch along a curve keep every point near it on both sheets") {
  std::mt19937 rng(1401);
  const int depth = 7;
  const double h = node_width(depth), diagonal = std::sqrt(3.0) * h;
  for (int e = 0; e < 9; ++e) {
    const TouchingPair pair = e % 3 == 2 ? sphere_pair(rng, h) : torus_pair(rng, e % 3 == 0, h);
    Surface s(pair.formula);
    const runtime::PointCloud cloud = run(s, depth);
    const testing::PointIndex index(cloud, h);
    std::size_t tested = 0, missed = 0;
    for (const Vec3& q : pair.samples) {
      if (!inside_box(q, 2 * h)) continue;
      ++tested;
      missed += !index.any_within(q, diagonal);
    }
    CAPTURE(pair.name);
    CAPTURE(e);
    CHECK(tested > 1000);
    CHECK(missed == 0);
  }
}

TEST_CASE("property: a cone's apex has a point, flagged singular, whatever its half-angle and axis") {
  std::mt19937 rng(1402);
  std::uniform_real_distribution<double> angle(5, 60), shift(-0.3, 0.3);
  const int depth = 6;
  const double h = node_width(depth), diagonal = std::sqrt(3.0) * h;
  for (int e = 0; e < 12; ++e) {
    const double alpha = angle(rng) * pi / 180, t = std::tan(alpha);
    const Vec3 apex{shift(rng), shift(rng), shift(rng)};
    const auto frame = random_frame(rng);
    const std::string u = local(frame, apex, 0), v = local(frame, apex, 1), w = local(frame, apex, 2);
    Surface s(u + "^2+" + v + "^2-" + number(t * t) + "*" + w + "^2");
    const runtime::PointCloud cloud = run(s, depth);
    const testing::PointIndex singular(cloud, h, [](const runtime::CloudPoint& p) { return (p.flags & runtime::Singular) != 0; });
    const testing::PointIndex all(cloud, h);
    CAPTURE(alpha * 180 / pi);
    CHECK(singular.any_within(apex, diagonal));
    // and no hole around it: the cone's points within ten nodes of the apex
    std::size_t missed = 0;
    for (int a = 0; a < 60; ++a) {
      for (double along = -10 * h; along <= 10 * h; along += 0.5 * h) {
        const double phi = 2 * pi * a / 60;
        missed += !all.any_within(from_local(frame, apex, {t * along * std::cos(phi), t * along * std::sin(phi), along}), diagonal);
      }
    }
    CHECK(missed == 0);
  }
}

TEST_CASE("property: a cone pinched into two sheets closer than a node keeps both up to their tips") {
  std::mt19937 rng(1405);
  std::uniform_real_distribution<double> angle(5, 60), shift(-0.3, 0.3), gap(0.05, 0.4);
  const int depth = 6;
  const double h = node_width(depth), diagonal = std::sqrt(3.0) * h;
  for (int e = 0; e < 12; ++e) {
    const double t = std::tan(angle(rng) * pi / 180), tip = gap(rng) * h;  // the sheets' tips at w = +-tip
    const Vec3 centre{shift(rng), shift(rng), shift(rng)};
    const auto frame = random_frame(rng);
    const std::string u = local(frame, centre, 0), v = local(frame, centre, 1), w = local(frame, centre, 2);
    Surface s(u + "^2+" + v + "^2-" + number(t * t) + "*" + w + "^2+" + number(t * t * tip * tip));
    const runtime::PointCloud cloud = run(s, depth);
    const testing::PointIndex all(cloud, h);
    std::size_t missed = 0;
    for (int a = 0; a < 60; ++a) {
      for (double along = tip; along <= 10 * h; along += 0.25 * h) {
        const double phi = 2 * pi * a / 60, radius = t * std::sqrt(along * along - tip * tip);
        for (double side : {-1.0, 1.0})
          missed += !all.any_within(from_local(frame, centre, {radius * std::cos(phi), radius * std::sin(phi), side * along}), diagonal);
      }
    }
    CAPTURE(std::atan(t) * 180 / pi);
    CAPTURE(tip / h);
    CHECK(missed == 0);
  }
}

namespace {

// Two surfaces crossing along lines, each line a point and a unit direction.
struct Crossing {
  std::string formula;
  std::vector<std::array<Vec3, 2>> lines;
};

// Two planes through a random line at an angle of 30 to 90 degrees.
Crossing two_planes(std::mt19937& rng) {
  std::uniform_real_distribution<double> shift(-0.3, 0.3), angle(30, 90);
  const Vec3 q{shift(rng), shift(rng), shift(rng)};
  const auto frame = random_frame(rng);  // the line runs along frame[2]
  const double theta = angle(rng) * pi / 180;
  const Vec3 n2 = add(std::array<double, 3>{0, 0, 0}, add(frame[0], frame[1], std::tan(theta)), 1 / std::hypot(1.0, std::tan(theta)));
  const auto plane = [&](const Vec3& n) {
    return "(" + number(n[0]) + "*(x-" + number(q[0]) + ")+" + number(n[1]) + "*(y-" + number(q[1]) + ")+" + number(n[2]) + "*(z-" +
           number(q[2]) + "))";
  };
  return {plane(frame[0]) + "*" + plane(n2), {{q, frame[2]}}};
}

// A plane through a line on a cylinder, at 30 to 90 degrees to the
// cylinder's tangent plane there: they cross along that line and a second.
Crossing plane_and_cylinder(std::mt19937& rng) {
  std::uniform_real_distribution<double> shift(-0.2, 0.2), radius(0.25, 0.4), angle(30, 90);
  const Vec3 q{shift(rng), shift(rng), shift(rng)};
  const auto frame = random_frame(rng);  // line along frame[2]; the axis at q + rho frame[0]
  const double rho = radius(rng), theta = angle(rng) * pi / 180;
  // The plane's normal makes the angle theta with frame[0], the cylinder's normal on the line.
  const Vec3 n = add(add({0, 0, 0}, frame[0], std::cos(theta)), frame[1], std::sin(theta));
  const Vec3 chord = add(add({0, 0, 0}, frame[0], std::sin(theta)), frame[1], -std::cos(theta));  // in the plane, across the axis
  const Vec3 second = add(q, chord, 2 * rho * std::sin(theta));
  const std::string u = local(frame, q, 0), v = local(frame, q, 1);
  const std::string plane = "(" + number(n[0]) + "*(x-" + number(q[0]) + ")+" + number(n[1]) + "*(y-" + number(q[1]) + ")+" +
                            number(n[2]) + "*(z-" + number(q[2]) + "))";
  return {plane + "*((" + u + "-" + number(rho) + ")^2+" + v + "^2-" + number(rho * rho) + ")", {{q, frame[2]}, {second, frame[2]}}};
}

double distance_to_line(const Vec3& p, const std::array<Vec3, 2>& line) {
  const Vec3 d = add(p, line[0], -1);
  return std::sqrt(std::max(0.0, dot(d, d) - dot(d, line[1]) * dot(d, line[1])));
}

}  // namespace

TEST_CASE("property: crossing lines are flagged singular along their length, and nothing far from them is") {
  std::mt19937 rng(1403);
  const int depth = 6;
  const double h = node_width(depth), diagonal = std::sqrt(3.0) * h;
  std::vector<Crossing> crossings;
  for (int e = 0; e < 6; ++e) crossings.push_back(e % 2 == 0 ? two_planes(rng) : plane_and_cylinder(rng));
  // on the lattice: the x axis, and lines on the lattice planes y = 0, x = 0
  crossings.push_back({"y*z", {{Vec3{0, 0, 0}, Vec3{1, 0, 0}}}});
  crossings.push_back({"y^2-z^2", {{Vec3{0, 0, 0}, Vec3{1, 0, 0}}}});
  crossings.push_back({"x*(x^2+(y-0.25)^2-0.0625)", {{Vec3{0, 0, 0}, Vec3{0, 0, 1}}, {Vec3{0, 0.5, 0}, Vec3{0, 0, 1}}}});
  crossings.push_back({"(x-0.25)*(y+0.5)", {{Vec3{0.25, -0.5, 0}, Vec3{0, 0, 1}}}});
  for (const Crossing& crossing : crossings) {
    Surface s(crossing.formula);
    const runtime::PointCloud cloud = run(s, depth);
    const testing::PointIndex singular(cloud, h, [](const runtime::CloudPoint& p) { return (p.flags & runtime::Singular) != 0; });
    std::size_t samples = 0, flagged = 0;
    for (const auto& line : crossing.lines) {
      for (double t = -2; t <= 2; t += 0.25 * h) {
        const Vec3 p = add(line[0], line[1], t);
        if (!inside_box(p, 3 * h)) continue;
        ++samples;
        flagged += singular.any_within(p, diagonal);
      }
    }
    std::size_t far = 0;
    for (const runtime::CloudPoint& p : cloud.points) {
      if ((p.flags & runtime::Singular) == 0) continue;
      double nearest = INFINITY;
      for (const auto& line : crossing.lines) nearest = std::min(nearest, distance_to_line(testing::position(p), line));
      far += nearest > 2 * h;
    }
    CAPTURE(crossing.formula);
    REQUIRE(samples > 50);
    CHECK(static_cast<double>(flagged) >= 0.95 * static_cast<double>(samples));
    CHECK(far == 0);
  }
}

namespace {

// A random quadric with its zero set through the box: x^T A x + b . x + c.
std::string random_quadric(std::mt19937& rng) {
  std::uniform_real_distribution<double> coefficient(-1, 1), offset(-0.3, 0.3);
  const Vec3 centre{offset(rng), offset(rng), offset(rng)};
  std::string q = "(";
  const char* names[3] = {"x", "y", "z"};
  for (int i = 0; i < 3; ++i) {
    for (int j = i; j < 3; ++j) {
      q += "+" + number(coefficient(rng)) + "*(" + names[i] + "-" + number(centre[static_cast<std::size_t>(i)]) + ")*(" + names[j] +
           "-" + number(centre[static_cast<std::size_t>(j)]) + ")";
    }
  }
  return q + "-" + number(0.1 + 0.2 * (coefficient(rng) + 1) / 2) + ")";
}

std::string random_product(std::mt19937& rng, int factors) {
  std::string p = random_quadric(rng);
  for (int k = 1; k < factors; ++k) p += "*" + random_quadric(rng);
  return p;
}

// Whether f has a zero within `radius` of p: a sign change along the
// gradient's line through p (by central differences) or on a small grid
// about p.
bool zero_near(const Surface& f, const Vec3& p, double radius) {
  const double step = 1e-6;
  Vec3 g{};
  for (std::size_t a = 0; a < 3; ++a) {
    Vec3 forward = p, back = p;
    forward[a] += step;
    back[a] -= step;
    g[a] = (f(forward) - f(back)) / (2 * step);
  }
  const double f0 = f(p);
  if (f0 == 0) return true;
  const auto opposite = [&](const Vec3& q) {
    const double v = f(q);
    return v == 0 || (v < 0) != (f0 < 0);
  };
  if (std::isfinite(dot(g, g)) && dot(g, g) > 0) {
    const Vec3 d = unit(g);
    for (int k = -32; k <= 32; ++k) {
      if (opposite(add(p, d, radius * k / 32))) return true;
    }
  }
  const double half = radius / std::sqrt(3.0);
  for (int i = -2; i <= 2; ++i) {
    for (int j = -2; j <= 2; ++j) {
      for (int k = -2; k <= 2; ++k) {
        if (opposite({p[0] + half * i / 2, p[1] + half * j / 2, p[2] + half * k / 2})) return true;
      }
    }
  }
  return false;
}

}  // namespace

TEST_CASE("property: high-degree products and sums have no point farther than two nodes from the surface, with every test") {
  std::mt19937 rng(1404);
  const int depth = 6;
  const double h = node_width(depth);
  for (int e = 0; e < 6; ++e) {
    const std::string formula =
        e % 2 == 0 ? random_product(rng, 4 + e / 2 % 2) : random_product(rng, 4) + "+" + number(0.05) + "*" + random_product(rng, 3);
    for (auto test : {runtime::ExclusionTest::Interval, runtime::ExclusionTest::Affine, runtime::ExclusionTest::MeanValue}) {
      Surface s(formula);
      const runtime::PointCloud cloud = run(s, depth, test);
      std::size_t far = 0;
      for (const runtime::CloudPoint& p : cloud.points) {
        const bool bad = !zero_near(s, testing::position(p), 2 * h);
        far += bad;
        if (bad) MESSAGE("no zero within two nodes of " << p.position[0] << ", " << p.position[1] << ", " << p.position[2]);
      }
      CAPTURE(e);
      CAPTURE(static_cast<int>(test));
      CHECK(cloud.points.size() > 100);
      CHECK(far == 0);
    }
  }
}

TEST_CASE("every one of the 192 nodes of T9(x) + T9(y) + T9(z) + 1 is flagged singular, and no other point is") {
  Surface s("T(9, x) + T(9, y) + T(9, z) + 1");
  runtime::EngineOptions options;
  options.box = {{-1.1, -1.1, -1.1}, {1.1, 1.1, 1.1}};
  options.depth = 7;
  const runtime::PointCloud cloud = runtime::generate(runtime::compile_surface(s.graph, s.root, runtime::ExclusionTest::MeanValue), options);
  const double h = 2.2 / 128;
  // The nodes: every coordinate a critical point cos(k pi / 9) of T9, one with T9 = 1, two with T9 = -1.
  std::vector<Vec3> nodes;
  for (int a = 2; a <= 8; a += 2) {
    for (int b = 1; b <= 7; b += 2) {
      for (int c = 1; c <= 7; c += 2) {
        const double p = std::cos(a * pi / 9), q = std::cos(b * pi / 9), r = std::cos(c * pi / 9);
        for (const Vec3& node : {Vec3{p, q, r}, Vec3{q, p, r}, Vec3{q, r, p}}) nodes.push_back(node);
      }
    }
  }
  const testing::PointIndex singular(cloud, h, [](const runtime::CloudPoint& p) { return (p.flags & runtime::Singular) != 0; });
  std::size_t flagged = 0, stray = 0;
  for (const Vec3& node : nodes) flagged += singular.any_within(node, std::sqrt(3.0) * h);
  for (const runtime::CloudPoint& p : cloud.points) {
    if ((p.flags & runtime::Singular) == 0) continue;
    double nearest = INFINITY;
    for (const Vec3& node : nodes) nearest = std::min(nearest, testing::distance(node, testing::position(p)));
    stray += nearest > 2 * h;
  }
  CHECK(nodes.size() == 192);
  CHECK(flagged == 192);
  CHECK(stray == 0);
}

TEST_CASE("a surface on the lattice's planes gives one point per surface cell, and no two points coincide") {
  struct Case {
    const char* formula;
    int depth;
    std::size_t points;  // 0: not known in closed form
  };
  for (const Case& c : {Case{"z", 4, 256}, Case{"x", 5, 1024}, Case{"y*z", 5, 0}, Case{"x^2+y^2+z^2", 4, 1},
                        Case{"x^2 y^2 + y^2 z^2 + z^2 x^2 - x y z", 6, 0}}) {
    Surface s(c.formula);
    const runtime::PointCloud cloud = run(s, c.depth);
    std::set<Vec3> distinct;
    for (const runtime::CloudPoint& p : cloud.points) distinct.insert(testing::position(p));
    CAPTURE(std::string(c.formula));
    CHECK(distinct.size() == cloud.points.size());
    if (c.points != 0) CHECK(cloud.points.size() == c.points);
  }
}
