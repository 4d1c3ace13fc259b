#include "isocloud/render/ray_roots.h"

#include <array>
#include <cmath>
#include <limits>
#include <vector>

#include <glm/geometric.hpp>

namespace isocloud::render {

double root_resolution(double eps, double length) {
  const double ulp = std::nextafter(length, std::numeric_limits<double>::infinity()) - length;
  return std::max(eps, 8 * ulp);
}

bool vanishes_within(double value, const glm::dvec3& gradient, double rounding, double width) {
  return std::abs(value) <= glm::length(gradient) * width + rounding;
}

namespace {

// Children per split: one call of the ray kernel, which is vectorised eight wide.
constexpr int split_count = 8;

struct Segment {
  double lo, hi;
  // f changes sign across it and is monotone on it: it holds exactly one root.
  bool bracket = false;
  double f_lo = 0, f_hi = 0;
};

bool excludes_zero(isocloud_interval r) { return r.lo > 0 || r.hi < 0; }
bool holds_zero(isocloud_interval r) { return r.lo <= 0 && r.hi >= 0; }
bool same_sign(double a, double b) { return (a > 0 && b > 0) || (a < 0 && b < 0); }

class RootFinder {
 public:
  RootFinder(const codegen::Evaluator& f, const glm::dvec3& entry, const glm::dvec3& direction, double length,
             const RootSearch& search, RootWork& work, std::vector<Segment>& stack)
      : f_(f), entry_(entry), direction_(direction), length_(length), search_(search), work_(work),
        width_(root_resolution(search.eps, length)),
        ray_{entry.x, entry.y, entry.z, direction.x, direction.y, direction.z}, stack_(stack) {}

  // Depth first, nearest segment first, so the first root found is the first on the ray.
  std::optional<Root> run() {
    if (!(length_ >= 0)) return std::nullopt;
    stack_.clear();
    if (!may_hold_root(0, length_)) return std::nullopt;
    stack_.push_back({0, length_});
    while (!stack_.empty()) {
      const Segment segment = stack_.back();
      stack_.pop_back();
      const bool leaf = segment.bracket || segment.hi - segment.lo <= width_;
      // A split encloses its children and at most all their ends; settling, a point and a bracket.
      if (used_ + (leaf ? 2 : 2 * split_count + 1) > search_.max_segments) {
        ++work_.at_limit;
        return std::nullopt;
      }
      if (!leaf) {
        split(segment);
      } else if (std::optional<Root> root = settle(segment)) {
        return root;
      }
    }
    return std::nullopt;
  }

 private:
  glm::dvec3 at(double s) const { return entry_ + s * direction_; }

  double value(double s) const {
    const glm::dvec3 p = at(s);
    return f_.point(p.x, p.y, p.z);
  }

  // Whether the enclosure of f over [lo, hi] holds zero: one evaluation,
  // which passes over most rays that miss the surface at the cost of one
  // segment rather than a split's eight.
  bool may_hold_root(double lo, double hi) {
    const isocloud_interval t{lo, hi};
    isocloud_interval v, slope;
    enclose(1, &t, &v, &slope);
    return holds_zero(v);
  }

  // Pushes the children of `segment` that may hold a root, the farthest
  // first. A child on which f is monotone (its slope's enclosure leaves out
  // zero) holds one root where f's values at its ends differ in sign, and
  // none where they agree. It is dropped only when enclosures of f at its
  // ends agree too, so that rounding cannot hide a root that lies next to
  // an end; a bracket needs no such proof, as the acceptance test judges
  // whatever Illinois finds in it.
  void split(const Segment& segment) {
    std::array<isocloud_interval, split_count> t, v, slope;
    std::array<double, split_count + 1> ends;
    for (int j = 0; j <= split_count; ++j)
      ends[j] = j == split_count ? segment.hi : segment.lo + (segment.hi - segment.lo) * j / split_count;
    for (int j = 0; j < split_count; ++j) t[j] = {ends[j], ends[j + 1]};
    enclose(split_count, t.data(), v.data(), slope.data());
    std::array<double, split_count + 1> f_at;
    f_at.fill(std::numeric_limits<double>::quiet_NaN());
    std::array<bool, split_count> monotone{}, agree{};
    std::array<bool, split_count + 1> proof_wanted{};
    for (int j = 0; j < split_count; ++j) {
      monotone[j] = holds_zero(v[j]) && excludes_zero(slope[j]);
      if (!monotone[j]) continue;
      for (const int e : {j, j + 1}) {
        if (std::isnan(f_at[e])) f_at[e] = value(ends[e]);
      }
      agree[j] = same_sign(f_at[j], f_at[j + 1]);
      proof_wanted[j] = proof_wanted[j] || agree[j];
      proof_wanted[j + 1] = agree[j];
    }
    const std::array<isocloud_interval, split_count + 1> at_end = end_enclosures(ends, proof_wanted);
    for (int j = split_count - 1; j >= 0; --j) {
      if (!holds_zero(v[j])) continue;
      Segment child{ends[j], ends[j + 1]};
      if (agree[j]) {
        const isocloud_interval a = at_end[j], b = at_end[j + 1];
        if ((a.lo > 0 && b.lo > 0) || (a.hi < 0 && b.hi < 0)) continue;
      } else if (monotone[j] && std::isfinite(f_at[j]) && std::isfinite(f_at[j + 1])) {
        child = {ends[j], ends[j + 1], true, f_at[j], f_at[j + 1]};
      }
      stack_.push_back(child);
    }
  }

  void enclose(std::size_t n, const isocloud_interval* t, isocloud_interval* value, isocloud_interval* slope) {
    f_.ray_batch(n, ray_.data(), t, value, slope);
    work_.segments += n;
    used_ += n;
  }

  // Enclosures of f at the wanted ends (the others left empty), in one call.
  std::array<isocloud_interval, split_count + 1> end_enclosures(const std::array<double, split_count + 1>& ends,
                                                                 const std::array<bool, split_count + 1>& wanted) {
    std::array<isocloud_interval, split_count + 1> points, values, slopes, at{};
    std::size_t n = 0;
    for (int j = 0; j <= split_count; ++j) {
      if (wanted[j]) points[n++] = {ends[j], ends[j]};
    }
    if (n == 0) return at;
    enclose(n, points.data(), values.data(), slopes.data());
    for (int j = 0, k = 0; j <= split_count; ++j) {
      if (wanted[j]) at[j] = values[static_cast<std::size_t>(k++)];
    }
    return at;
  }

  // A bracket or a segment too narrow to split: its root, if f vanishes
  // there within the tolerance and the point is kept.
  std::optional<Root> settle(const Segment& segment) {
    double a = segment.f_lo, b = segment.f_hi;
    if (!segment.bracket) {
      a = value(segment.lo);
      b = value(segment.hi);
    }
    const bool sign_change = (a <= 0 && b >= 0) || (a >= 0 && b <= 0);
    const Bracket found = sign_change ? illinois(segment.lo, segment.hi, a, b)
                                      : Bracket{0.5 * (segment.lo + segment.hi), segment.lo, segment.hi};
    std::optional<Root> root = accept(found, sign_change);
    if (!root) ++work_.rejected;
    return root;
  }

  // A candidate s and the segment [lo, hi] around it where the root lies.
  struct Bracket {
    double s, lo, hi;
  };

  // The candidate is a root where f vanishes at it within the tolerance and
  // f is bounded around it: a pole, across which f changes sign too, has
  // |f| / |grad f| as small as a root's, but no bounded enclosure.
  std::optional<Root> accept(const Bracket& candidate, bool sign_change) {
    const glm::dvec3 p = at(candidate.s);
    double g[3];
    const double v = f_.gradient(p.x, p.y, p.z, g);
    const std::array<isocloud_interval, 2> t{{{candidate.s, candidate.s}, {candidate.lo, candidate.hi}}};
    std::array<isocloud_interval, 2> enclosure, slope;
    enclose(2, t.data(), enclosure.data(), slope.data());
    const double rounding = 0.5 * (enclosure[0].hi - enclosure[0].lo);
    const bool bounded = std::isfinite(enclosure[1].lo) && std::isfinite(enclosure[1].hi);
    const glm::dvec3 gradient{g[0], g[1], g[2]};
    if (!std::isfinite(rounding) || !bounded || !vanishes_within(v, gradient, rounding, width_)) return std::nullopt;
    if (search_.keep && !search_.keep(p)) return std::nullopt;
    return Root{candidate.s, v, gradient, sign_change};
  }

  // The Illinois variant of regula falsi on a bracket [lo, hi] with f(lo) =
  // a and f(hi) = b of opposite signs (or zero), down to the resolution; it
  // halves the weight of an end kept twice in a row, and bisects where the
  // secant step stalls. The candidate is the end nearer zero.
  Bracket illinois(double lo, double hi, double a, double b) const {
    if (a == 0) return {lo, lo, lo};
    if (b == 0) return {hi, hi, hi};
    double wa = a, wb = b;
    int kept = 0;  // -1: lo was kept last, +1: hi was
    for (int k = 0; k < 200 && hi - lo > width_; ++k) {
      double c = k < 100 ? (lo * wb - hi * wa) / (wb - wa) : 0.5 * (lo + hi);
      if (!(c > lo && c < hi)) c = 0.5 * (lo + hi);
      if (!(c > lo && c < hi)) break;
      const double fc = value(c);
      if (fc == 0 || std::isnan(fc)) return {c, c, c};
      if (same_sign(fc, a)) {
        lo = c;
        a = wa = fc;
        if (kept == +1) wb *= 0.5;
        kept = +1;
      } else {
        hi = c;
        b = wb = fc;
        if (kept == -1) wa *= 0.5;
        kept = -1;
      }
    }
    return {std::abs(a) <= std::abs(b) ? lo : hi, lo, hi};
  }

  const codegen::Evaluator& f_;
  glm::dvec3 entry_, direction_;
  double length_;
  const RootSearch& search_;
  RootWork& work_;
  double width_;
  std::array<double, 6> ray_;
  std::vector<Segment>& stack_;
  std::size_t used_ = 0;  // segments this search has evaluated
};

}  // namespace

std::optional<Root> first_root(const codegen::Evaluator& f, const glm::dvec3& entry, const glm::dvec3& direction,
                               double length, const RootSearch& search, RootWork& work) {
  thread_local std::vector<Segment> stack;  // kept from ray to ray: no allocation per search
  return RootFinder(f, entry, direction, length, search, work, stack).run();
}

}  // namespace isocloud::render
