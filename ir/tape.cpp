#include "isocloud/ir/tape.h"

#include <algorithm>

namespace isocloud::ir {

std::vector<NodeId> reachable(const Graph& graph, std::span<const NodeId> roots) {
  std::vector<bool> seen(graph.size(), false);
  std::vector<NodeId> stack(roots.begin(), roots.end());
  std::vector<NodeId> found;
  while (!stack.empty()) {
    const NodeId id = stack.back();
    stack.pop_back();
    if (seen[id]) continue;
    seen[id] = true;
    found.push_back(id);
    const Node& node = graph.node(id);
    const int ops = arity(node.op);
    if (ops >= 1) stack.push_back(node.a);
    if (ops >= 2) stack.push_back(node.b);
  }
  std::sort(found.begin(), found.end());
  return found;
}

Tape::Tape(const Graph& graph, std::span<const NodeId> roots) {
  const std::vector<NodeId> order = reachable(graph, roots);
  // Indexed by node id, as reachable() already is: a hash map's lookups
  // missed the caches on formulas of a megabyte.
  std::vector<std::uint32_t> slot(graph.size());
  instructions_.reserve(order.size());
  for (NodeId id : order) {
    const Node& node = graph.node(id);
    const int ops = arity(node.op);
    instructions_.push_back(Instruction{node.op, ops >= 1 ? slot[node.a] : 0, ops >= 2 ? slot[node.b] : 0, node.n, node.value});
    slot[id] = static_cast<std::uint32_t>(instructions_.size() - 1);
  }
  outputs_.reserve(roots.size());
  for (NodeId root : roots) outputs_.push_back(slot[root]);
}

}  // namespace isocloud::ir
