#include "isocloud/ir/op.h"

#include <array>

namespace isocloud::ir {

namespace {

constexpr std::size_t op_count = static_cast<std::size_t>(Op::Cheb) + 1;

constexpr std::array<OpInfo, op_count> infos = {{
    {"const", 0, false}, {"var", 0, false},
    {"+", 2, true},      {"-", 2, false},    {"*", 2, true},     {"/", 2, false},
    {"neg", 1, false},   {"^", 1, false},    {"pow", 2, false},
    {"sqrt", 1, false},  {"abs", 1, false},  {"sign", 1, false}, {"exp", 1, false},
    {"log", 1, false},   {"sin", 1, false},  {"cos", 1, false},  {"tan", 1, false},
    {"asin", 1, false},  {"acos", 1, false}, {"atan", 1, false}, {"atan2", 2, false},
    {"sinh", 1, false},  {"cosh", 1, false}, {"tanh", 1, false}, {"min", 2, true},
    {"max", 2, true},    {"T", 1, false},
}};

}  // namespace

const OpInfo& op_info(Op op) { return infos[static_cast<std::size_t>(op)]; }

}  // namespace isocloud::ir
