// Affine arithmetic over a box, for the paper's comparison of exclusion
// tests (its Table II). Forms are Messine's AF1: x0 + x1 e1 + x2 e2 + x3 e3
// + r [-1, 1], one noise symbol per coordinate of the box and one term that
// gathers every nonlinear and rounding error, so forms have a fixed size.
// Products, squares, sums and differences keep their correlations; other
// operations go through the interval operations of evaluator_ops.h.
#pragma once

#include <vector>

#include "isocloud/codegen/evaluator_ops.h"
#include "isocloud/ir/tape.h"

namespace isocloud::codegen {

struct AffineForm {
  double center = 0;
  double coefficient[3] = {0, 0, 0};
  double error = 0;    // >= 0; the radius of the gathered error term
  bool empty = false;  // undefined at every point of the box
};

// Interprets a tape in affine arithmetic. Holds scratch memory: one per thread.
class AffineEvaluator {
 public:
  explicit AffineEvaluator(ir::Tape tape);

  // An enclosure of the first root over the box: as sound as the interval
  // kernels (outward rounding, NaN bounds where nowhere defined).
  isocloud_interval operator()(isocloud_interval x, isocloud_interval y, isocloud_interval z);

 private:
  ir::Tape tape_;
  std::vector<AffineForm> slots_;
};

}  // namespace isocloud::codegen
