#include "set_exclusion.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace isocloud::runtime {

SetExclusion::SetExclusion(const ImplicitSet& set) {
  for (const SurfaceFunctions& f : set.functions) enclosures_.push_back(f.make_enclosure());
}

void SetExclusion::test(std::size_t n, const isocloud_interval* x, const isocloud_interval* y, const isocloud_interval* z,
                        bool* holds, bool* pole, BoxForm* forms) {
  for (std::size_t i = 0; i < n; ++i) holds[i] = true;
  if (pole != nullptr) std::fill(pole, pole + n, false);
  // A function whose test has no form gets unbounded starts, from which
  // children_excluded concludes nothing: a curve's other function still may.
  const isocloud_interval entire = isocloud_iv_entire();
  const FormStart none{entire, {entire, entire, entire}};
  bool known = false;
  for (std::size_t k = 0; k < enclosures_.size(); ++k) {
    const bool wrote = enclosures_[k](n, x, y, z, out_.data(), forms != nullptr ? starts_.data() : nullptr);
    for (std::size_t i = 0; i < n; ++i) holds[i] = holds[i] && may_hold_surface(out_[i]);
    if (pole != nullptr) {
      for (std::size_t i = 0; i < n; ++i) pole[i] = pole[i] || may_hold_pole(out_[i]);
    }
    if (forms == nullptr) continue;
    known = known || wrote;
    for (std::size_t i = 0; i < n; ++i) {
      if (holds[i]) forms[i].functions[k] = wrote ? starts_[i] : none;
    }
  }
  if (forms == nullptr) return;
  for (std::size_t i = 0; i < n; ++i) {
    forms[i].known = known && holds[i];
    if (forms[i].known) forms[i].centre = {isocloud_iv_mid(x[i]), isocloud_iv_mid(y[i]), isocloud_iv_mid(z[i])};
  }
}

// In plain double arithmetic, with one allowance for all of its rounding:
// a bound of a child's form is F(c) plus three terms G_a (half - c_a), each
// the least or greatest of four products, summed in three additions. Each
// term is off by at most 2u of the largest of its products (u = 2^-53, one
// rounding in the offset, one in the product) and the sum by 3u of its
// terms' magnitudes, so 16u of `size` (which bounds them all) and an
// absolute 2^-1060 for underflow cover it: a child is excluded only where
// its exact form is. Outward rounding at every operation, as the kernels
// round, took several times as long: on Cyclide, whose vectorised form costs
// 18 ns a box, more than the tests it saved.
std::uint8_t SetExclusion::children_excluded(const BoxForm& parent, std::size_t functions, const Halves& halves) {
  if (!parent.known) return 0;
  unsigned excluded = 0;
  for (std::size_t k = 0; k < functions; ++k) {
    const FormStart& start = parent.functions[k];
    // A bound not finite (f undefined at the centre, G unbounded) says
    // nothing; past this, only an overflow makes `size` infinite.
    bool finite = std::isfinite(start.centre_value.lo) && std::isfinite(start.centre_value.hi);
    for (const isocloud_interval& g : start.gradient) finite = finite && std::isfinite(g.lo) && std::isfinite(g.hi);
    if (!finite) continue;
    double lo[3][2], hi[3][2];
    double size = std::max(std::fabs(start.centre_value.lo), std::fabs(start.centre_value.hi));
    for (std::size_t a = 0; a < 3; ++a) {
      const isocloud_interval g = start.gradient[a];
      double largest = 0;
      for (std::size_t h = 0; h < 2; ++h) {
        const double d_lo = halves[a][h].lo - parent.centre[a], d_hi = halves[a][h].hi - parent.centre[a];
        const double p1 = g.lo * d_lo, p2 = g.lo * d_hi, p3 = g.hi * d_lo, p4 = g.hi * d_hi;
        lo[a][h] = std::min({p1, p2, p3, p4});
        hi[a][h] = std::max({p1, p2, p3, p4});
        largest = std::max({largest, std::fabs(lo[a][h]), std::fabs(hi[a][h])});
      }
      size += largest;
    }
    if (!(size <= std::numeric_limits<double>::max())) continue;
    const double allowance = 0x1p-49 * size + 0x1p-1060;
    for (unsigned x = 0; x < 2; ++x) {
      const double lo_x = start.centre_value.lo + lo[0][x], hi_x = start.centre_value.hi + hi[0][x];
      for (unsigned y = 0; y < 2; ++y) {
        const double lo_y = lo_x + lo[1][y], hi_y = hi_x + hi[1][y];
        for (unsigned z = 0; z < 2; ++z) {
          // | rather than ||: the verdicts are data, and branching on them mispredicted.
          const bool out = (lo_y + lo[2][z] > allowance) | (hi_y + hi[2][z] < -allowance);
          excluded |= static_cast<unsigned>(out) << (x | y << 1 | z << 2);
        }
      }
    }
  }
  return static_cast<std::uint8_t>(excluded);
}

}  // namespace isocloud::runtime
