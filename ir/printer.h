// Prints expressions back in the formula language, so that parsing the text
// gives back the very same node (parse(print(e)) == e).
#pragma once

#include <string>
#include <string_view>

#include "isocloud/ir/graph.h"

namespace isocloud::ir {

// Subexpressions that are used more than once and are not tiny are printed
// once, as `let t1 = ...;` definitions before the expression, so the text stays
// proportional to the size of the DAG rather than of the expanded tree.
// `separator` goes after each definition: "\n" for one per line, " " to keep
// the whole formula on one line.
std::string to_formula(const Graph& graph, NodeId root, std::string_view separator = "\n");

// A double in its shortest round-trip form ("0.1", "-3", "1e-05").
std::string format_number(double value);

}  // namespace isocloud::ir
