#include "singular_points.h"

#include <algorithm>
#include <cmath>

#include "lanes.h"

namespace isocloud::runtime {

namespace {

using Vec = std::array<double, 3>;

// The corners' screen: a point passes when |grad f| <= corner_screen reach k,
// k the largest second-order change 2 |r| / |d|^2 the corners show (r a
// corner's departure from the tangent plane at p, d its offset from p).
// Generous, since eight directions can miss part of the Hessian.
constexpr double corner_screen = 4;
// The probe along the normal that screens the points, in nodes: a point is
// a candidate when |grad f| <= probe_screen h |H n|, with H n from the gradient's
// change over the probe (the first-order change across a few nodes no larger
// than the second-order one), which every point within a node diagonal of
// a singular point is.
constexpr double probe_step = 0.5;
constexpr double probe_screen = 2.5;
// The Newton iteration on grad f = 0: its Hessian by forward differences of
// the gradient, a sixteenth of a node long, and its steps.
constexpr double difference_step = 1.0 / 16;
constexpr int iterations = 8;
constexpr double damping = 1e-4;
// Where the walk ends, grad f must have all but vanished and f be zero
// against its change across a node (first and second order). Between two
// sheets that come close without meeting, or that touch along a curve, the
// walk stalls between them, where |f| is of the order of the gap squared: it
// passes only where the gap is below about 3% of a node, so that the flag
// stays on the touching curve rather than spreading over a band of the
// sheets (a hundred times this value flagged bands ten nodes wide).
constexpr double critical_slope = 0.1;
constexpr double critical_value = 1e-4;

// |v|: the plain square root, std::hypot (slow) only where the squares
// overflow; inline, since it runs for every point and every Newton step.
inline double norm(const Vec& v) {
  const double squares = v[0] * v[0] + v[1] * v[1] + v[2] * v[2];
  if (std::isfinite(squares)) [[likely]]
    return std::sqrt(squares);
  return std::hypot(v[0], v[1], v[2]);
}

// The Newton step's figures for lanes::native walks at once, each lane's
// operations those of one walk in the scalar code's order (no contraction
// into fused multiply-adds: -ffp-contract=off), so that a walk ends where it
// would alone; its divisions, two dozen a step, run a vector's width at a time.
using lanes::Native;
using Lanes3 = std::array<Native, 3>;
using Lanes33 = std::array<Lanes3, 3>;

Native determinant(const Lanes33& a) {
  return a[0][0] * (a[1][1] * a[2][2] - a[1][2] * a[2][1]) - a[0][1] * (a[1][0] * a[2][2] - a[1][2] * a[2][0]) +
         a[0][2] * (a[1][0] * a[2][1] - a[1][1] * a[2][0]);
}

// The damped least-squares Newton step on grad f = 0, d = -(H^2 + lambda I)^-1 H g
// with lambda = damping |H|^2: Newton's step along H's large eigenvalues, next
// to none along the small ones, as along a line of critical points where
// two sheets cross (H is singular there, and nearly so beside it, where a
// full step would be wild). By Cramer's rule on H and g scaled by 1 / |H|
// (the step is the same, and the determinant, of degree six in H, neither
// underflows nor overflows); zero where H vanishes.
Lanes3 critical_step(const Lanes33& unscaled, const Lanes3& gradient) {
  Native frobenius{};
  for (const Lanes3& row : unscaled) frobenius += row[0] * row[0] + row[1] * row[1] + row[2] * row[2];
  const Native scale = lanes::sqrt(frobenius);
  Lanes33 h{};
  Lanes3 g{};
  for (std::size_t i = 0; i < 3; ++i) {
    g[i] = gradient[i] / scale;
    for (std::size_t j = 0; j < 3; ++j) h[i][j] = unscaled[i][j] / scale;
  }
  Lanes33 a{};
  Lanes3 b{};
  for (std::size_t i = 0; i < 3; ++i) {
    b[i] = -(h[i][0] * g[0] + h[i][1] * g[1] + h[i][2] * g[2]);
    for (std::size_t j = 0; j < 3; ++j) a[i][j] = h[i][0] * h[0][j] + h[i][1] * h[1][j] + h[i][2] * h[2][j] + (i == j ? damping : 0.0);
  }
  const Native det = determinant(a);
  const auto solvable = (scale > 0) & lanes::finite(scale) & (det > 0) & lanes::finite(det);
  Lanes3 d{};
  for (std::size_t c = 0; c < 3; ++c) {
    Lanes33 replaced = a;
    for (std::size_t r = 0; r < 3; ++r) replaced[r][c] = b[r];
    d[c] = lanes::choose(solvable, determinant(replaced) / det, Native{});
  }
  return d;
}

}  // namespace

SingularPoints::SingularPoints(const std::array<double, 3>& node)
    : h_(std::max({node[0], node[1], node[2]})), reach_(std::hypot(node[0], node[1], node[2])) {}

void SingularPoints::evaluate(const SurfaceFunctions& f, std::size_t n) {
  f.gradient_batch(n, at_[0].data(), at_[1].data(), at_[2].data(), out_[0].data(), out_[1].data(), out_[2].data(), out_[3].data());
  evaluations_ += n;
}

// A point in each lane, its corners one after another: the largest of the
// ratios (none NaN) is the same in any order.
void SingularPoints::corners_allow(std::size_t n, const std::array<const double*, 3>& at, const std::array<const double*, 4>& value,
                                   const NodeColumns& nodes, bool* allow) const {
  for (std::size_t i = 0; i < n; i += lanes::native) {
    Lanes3 p{}, g{}, lo{}, hi{};
    for (std::size_t a = 0; a < 3; ++a) {
      p[a] = lanes::load<Native>(at[a] + i);
      g[a] = lanes::load<Native>(value[a + 1] + i);
      lo[a] = lanes::load<Native>(&nodes.lo[a][i]);
      hi[a] = lanes::load<Native>(&nodes.hi[a][i]);
    }
    const Native f = lanes::load<Native>(value[0] + i);
    Native curvature{};
#pragma GCC unroll 8
    for (std::size_t k = 0; k < 8; ++k) {
      const Native x = (((k >> 0) & 1) != 0 ? hi[0] : lo[0]) - p[0], y = (((k >> 1) & 1) != 0 ? hi[1] : lo[1]) - p[1],
                   z = (((k >> 2) & 1) != 0 ? hi[2] : lo[2]) - p[2];
      const Native squared = x * x + y * y + z * z;
      const Native departure = lanes::load<Native>(&nodes.value[k][i]) - f - (g[0] * x + g[1] * y + g[2] * z);
      const Native ratio = lanes::choose((squared > 0) & lanes::finite(departure), 2 * lanes::magnitude(departure) / squared, Native{});
      curvature = lanes::choose(curvature < ratio, ratio, curvature);
    }
    const Native squares = g[0] * g[0] + g[1] * g[1] + g[2] * g[2];
    Native slope = lanes::sqrt(squares);
    for (std::size_t lane = 0; lane < lanes::native; ++lane) {
      if (!std::isfinite(squares[lane])) slope[lane] = norm({g[0][lane], g[1][lane], g[2][lane]});  // norm's overflow case
    }
    const auto allowed = !(slope > corner_screen * reach_ * curvature);
    for (std::size_t lane = 0; lane < lanes::native; ++lane) allow[i + lane] = allowed[lane] != 0;
  }
}

std::uint64_t SingularPoints::test(const SurfaceFunctions& f, std::size_t n, const std::array<const double*, 3>& at,
                                   const std::array<const double*, 4>& value, const bool* screen, bool* singular) {
  evaluations_ = 0;
  for (auto& column : at_) column.resize(std::max(column.size(), 3 * n));
  for (auto& column : out_) column.resize(std::max(column.size(), 3 * n));
  probe(f, n, at, value, screen, singular);
  walks_.clear();
  for (std::size_t i : candidates_) {
    const Vec p{at[0][i], at[1][i], at[2][i]}, g{value[1][i], value[2][i], value[3][i]};
    walks_.push_back({i, p, norm(g), p, value[0][i], g, 0, true});
  }
  newton(f, walks_);
  for (const Candidate& w : walks_) {
    const Vec moved{w.at[0] - w.start[0], w.at[1] - w.start[1], w.at[2] - w.start[2]};
    // A walk that met a Hessian not finite (an overflow beside the point) proves nothing.
    singular[w.index] = std::isfinite(w.hessian) && norm(moved) <= reach_ && norm(w.gradient) <= critical_slope * h_ * w.hessian &&
                        std::fabs(w.value) <= critical_value * h_ * (w.start_slope + h_ * w.hessian);
  }
  return evaluations_;
}

// Every point whose gradient is not finite is singular; the candidates are
// the others that pass both screens.
void SingularPoints::probe(const SurfaceFunctions& f, std::size_t n, const std::array<const double*, 3>& at,
                           const std::array<const double*, 4>& value, const bool* screen, bool* singular) {
  candidates_.clear();
  probed_.clear();
  const double step = probe_step * h_;
  for (std::size_t i = 0; i < n; ++i) {
    const Vec g{value[1][i], value[2][i], value[3][i]};
    const double slope = norm(g);
    singular[i] = !std::isfinite(slope);
    if (singular[i] || !screen[i]) continue;
    if (slope == 0) {
      candidates_.push_back(i);
      continue;
    }
    for (std::size_t a = 0; a < 3; ++a) at_[a][probed_.size()] = at[a][i] + step * g[a] / slope;
    probed_.push_back(i);
  }
  evaluate(f, probed_.size());
  for (std::size_t k = 0; k < probed_.size(); ++k) {
    const std::size_t i = probed_[k];
    const Vec change{out_[1][k] - value[1][i], out_[2][k] - value[2][i], out_[3][k] - value[3][i]};
    const double slope = norm({value[1][i], value[2][i], value[3][i]});
    if (slope <= probe_screen * h_ * norm(change) / step) candidates_.push_back(i);
  }
  std::sort(candidates_.begin(), candidates_.end());
}

// Newton's iteration on grad f = 0 from each candidate, all candidates in
// each batch; a walk that strays beyond twice the reach stops.
void SingularPoints::newton(const SurfaceFunctions& f, std::vector<Candidate>& walks) {
  const double eps = difference_step * h_;
  for (int iteration = 0; iteration < iterations; ++iteration) {
    std::size_t m = 0;
    for (const Candidate& w : walks) {
      if (!w.alive) continue;
      for (std::size_t a = 0; a < 3; ++a, ++m) {
        for (std::size_t b = 0; b < 3; ++b) at_[b][m] = w.at[b] + (a == b ? eps : 0);
      }
    }
    if (m == 0) return;
    evaluate(f, m);
    stepping_.clear();
    for (Candidate& w : walks) {
      if (w.alive) stepping_.push_back(&w);
    }
    for (std::size_t first = 0; first < stepping_.size(); first += lanes::native) step(first, eps);
    std::size_t k = 0;
    for (const Candidate& w : walks) {
      if (!w.alive) continue;
      for (std::size_t a = 0; a < 3; ++a) at_[a][k] = w.at[a];
      ++k;
    }
    evaluate(f, k);
    k = 0;
    for (Candidate& w : walks) {
      if (!w.alive) continue;
      w.value = out_[0][k];
      w.gradient = {out_[1][k], out_[2][k], out_[3][k]};
      w.alive = std::isfinite(w.value) && std::isfinite(norm(w.gradient));
      ++k;
    }
  }
}

// The Newton step of the walks stepping_[first ...] (lanes::native of them,
// or the rest), from their gradients' differences at out_ (three rows each).
void SingularPoints::step(std::size_t first, double eps) {
  const std::size_t count = std::min(lanes::native, stepping_.size() - first);
  Lanes33 h{};
  Lanes3 g{};
  for (std::size_t lane = 0; lane < lanes::native; ++lane) {
    const std::size_t k = first + std::min(lane, count - 1);  // a short chunk repeats its last walk
    for (std::size_t b = 0; b < 3; ++b) {
      g[b][lane] = stepping_[k]->gradient[b];
      for (std::size_t a = 0; a < 3; ++a) h[b][a][lane] = out_[1 + b][3 * k + a];
    }
  }
  for (std::size_t a = 0; a < 3; ++a) {
    for (std::size_t b = 0; b < 3; ++b) h[b][a] = (h[b][a] - g[b]) / eps;
  }
  for (std::size_t a = 0; a < 3; ++a) {
    for (std::size_t b = 0; b < a; ++b) h[a][b] = h[b][a] = 0.5 * (h[a][b] + h[b][a]);
  }
  const Native hessian = lanes::sqrt(h[0][0] * h[0][0] + h[1][1] * h[1][1] + h[2][2] * h[2][2] +
                              2 * (h[0][1] * h[0][1] + h[0][2] * h[0][2] + h[1][2] * h[1][2]));
  const Lanes3 d = critical_step(h, g);
  for (std::size_t lane = 0; lane < count; ++lane) {
    Candidate& w = *stepping_[first + lane];
    w.hessian = hessian[lane];
    for (std::size_t a = 0; a < 3; ++a) w.at[a] += d[a][lane];
    const Vec moved{w.at[0] - w.start[0], w.at[1] - w.start[1], w.at[2] - w.start[2]};
    w.alive = std::isfinite(w.hessian) && norm(moved) <= 2 * reach_;
  }
}

}  // namespace isocloud::runtime
