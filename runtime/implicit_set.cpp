#include "isocloud/runtime/implicit_set.h"

#include <stdexcept>

namespace isocloud::runtime {

void check_set(const ImplicitSet& set) {
  const bool surface = set.kind == ObjectKind::Surface && set.functions.size() == 1;
  const bool curve = set.kind == ObjectKind::Curve && set.functions.size() == 2;
  if (!surface && !curve) throw std::invalid_argument("an implicit set is one function (a surface) or two (a curve)");
}

}  // namespace isocloud::runtime
