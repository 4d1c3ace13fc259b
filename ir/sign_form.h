// The same surface without its divisions: f = a / q + c, with q >= 0 by
// construction (an even power, a square root, a sum of such), has the sign
// of a + c q wherever f is defined. A curvature surface K = k is
// N / |grad g|^4 - k, whose poles and orders of magnitude of change within
// a cell defeat both the interval test and the engine's first-order tests
// (singular flags); N - k |grad g|^4 is a polynomial where g is one.
#pragma once

#include "isocloud/ir/graph.h"

namespace isocloud::ir {

// f with the divisions by non-negative denominators of its top-level sum
// cleared, one denominator at a time (a few at most). Same sign and zero set
// as f wherever f is defined; it may vanish where f is undefined (q = 0 and
// a = 0), which the engine then draws as a singular point. f itself where
// there is nothing to clear.
NodeId sign_form(Graph& graph, NodeId f);

}  // namespace isocloud::ir
