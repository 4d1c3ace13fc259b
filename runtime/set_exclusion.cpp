#include "set_exclusion.h"

#include <algorithm>

namespace isocloud::runtime {

SetExclusion::SetExclusion(const ImplicitSet& set) {
  for (const SurfaceFunctions& f : set.functions) enclosures_.push_back(f.make_enclosure());
}

void SetExclusion::test(std::size_t n, const isocloud_interval* x, const isocloud_interval* y, const isocloud_interval* z,
                        bool* holds, bool* pole) {
  for (std::size_t i = 0; i < n; ++i) holds[i] = true;
  if (pole != nullptr) std::fill(pole, pole + n, false);
  for (BoxEnclosure& enclose : enclosures_) {
    enclose(n, x, y, z, out_.data());
    for (std::size_t i = 0; i < n; ++i) holds[i] = holds[i] && may_hold_surface(out_[i]);
    if (pole != nullptr) {
      for (std::size_t i = 0; i < n; ++i) pole[i] = pole[i] || may_hold_pole(out_[i]);
    }
  }
}

}  // namespace isocloud::runtime
