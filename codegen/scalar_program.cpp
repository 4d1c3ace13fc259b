#include "isocloud/codegen/scalar_program.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdlib>
#include <functional>
#include <map>
#include <optional>
#include <utility>

#include "isocloud/ir/scalar.h"

namespace isocloud::codegen {

namespace {

using ir::Instruction;
using ir::Op;

// ---- Sparse polynomials in x, y and z.

// A term's exponents, 16 bits each, x's lowest: multiplying terms adds keys.
using Key = std::uint64_t;
int exponent(Key k, int v) { return static_cast<int>((k >> (16 * v)) & 0xffffU); }
int degree(Key k) { return exponent(k, 0) + exponent(k, 1) + exponent(k, 2); }
Key without(Key k, int v) { return k & ~(Key{0xffffU} << (16 * v)); }

struct Term {
  Key key;
  double c;
};
using Polynomial = std::vector<Term>;  // by increasing key, no zero coefficient
using Expanded = std::optional<Polynomial>;

// Expansions past these are refused: their Horner forms would be long, or
// expanding them slow (a megabyte formula is a long sum).
constexpr std::size_t max_terms = 1024;
constexpr std::size_t max_products = std::size_t{1} << 16;
constexpr int max_degree = 40;

// Terms of equal key merged (in a fixed order) and zeros dropped; nothing
// where there are too many or a coefficient is not finite.
Expanded normalized(Polynomial p) {
  std::stable_sort(p.begin(), p.end(), [](const Term& a, const Term& b) { return a.key < b.key; });
  Polynomial out;
  for (const Term& t : p) {
    if (!out.empty() && out.back().key == t.key) out.back().c += t.c;
    else out.push_back(t);
  }
  std::erase_if(out, [](const Term& t) { return t.c == 0; });
  if (out.size() > max_terms) return std::nullopt;
  if (!std::all_of(out.begin(), out.end(), [](const Term& t) { return std::isfinite(t.c); })) return std::nullopt;
  return out;
}

Expanded sum(const Polynomial& a, const Polynomial& b, double sign) {
  Polynomial p = a;
  for (const Term& t : b) p.push_back({t.key, sign * t.c});
  return normalized(std::move(p));
}

Expanded product(const Polynomial& a, const Polynomial& b) {
  if (a.size() * b.size() > max_products) return std::nullopt;
  Polynomial p;
  for (const Term& s : a) {
    for (const Term& t : b) {
      if (degree(s.key) + degree(t.key) > max_degree) return std::nullopt;
      p.push_back({s.key + t.key, s.c * t.c});
    }
  }
  return normalized(std::move(p));
}

Expanded constant_polynomial(double c) { return normalized({{0, c}}); }

Expanded power(const Polynomial& a, int n) {
  Expanded result = constant_polynomial(1.0), square = a;
  for (unsigned e = static_cast<unsigned>(n); e != 0 && result && square; e >>= 1U) {
    if (e & 1U) result = product(*result, *square);
    if (e > 1) square = product(*square, *square);
  }
  return result && square ? result : std::nullopt;
}

// T_n as a polynomial in variable 0: t_k for k = n, n - 2, ..., from
// T_{k+1} = 2a T_k - T_{k-1}; the coefficients are integers, exact here.
Polynomial chebyshev_polynomial(int n) {
  std::vector<double> previous{1}, current{0, 1};
  for (int k = 1; k < n; ++k) {
    std::vector<double> next(current.size() + 1, 0.0);
    for (std::size_t i = 0; i < current.size(); ++i) next[i + 1] = 2 * current[i];
    for (std::size_t i = 0; i < previous.size(); ++i) next[i] -= previous[i];
    previous = std::exchange(current, std::move(next));
  }
  if (n == 0) current = previous;
  Polynomial p;
  for (std::size_t k = 0; k < current.size(); ++k) {
    if (current[k] != 0) p.push_back({Key{k}, current[k]});
  }
  return p;
}

Expanded chebyshev(const Polynomial& a, int n) {
  if (n > max_horner_chebyshev_order) return std::nullopt;
  const Polynomial t = chebyshev_polynomial(n);
  Expanded h = constant_polynomial(0.0);
  for (auto term = t.rbegin(); term != t.rend() && h; ++term) {
    const int gap = static_cast<int>(term == t.rbegin() ? 0 : std::prev(term)->key - term->key);
    Expanded shifted = power(a, gap);
    if (shifted) h = product(*h, *shifted);
    if (h) h = sum(*h, *constant_polynomial(term->c), 1.0);
  }
  if (h && t.front().key > 0) {
    const Expanded low = power(a, static_cast<int>(t.front().key));
    h = low ? product(*h, *low) : std::nullopt;
  }
  return h;
}

bool is_sum(const Expanded& p) { return p && p->size() > 1; }

// Expanding a product of sums can lose digits that the written form keeps:
// (x - 1)^6 near x = 1 expands into terms a million times its value. So
// products, powers and T_n of sums stay as the formula writes them (their
// sums are rewritten apart), and Horner's form only regroups sums of terms
// the formula writes out, whose error bound is then that of the sum itself.
bool keeps_conditioning(const Instruction& in, const Expanded* a, const Expanded* b) {
  switch (in.op) {
    case Op::Mul: return !(is_sum(*a) && is_sum(*b));
    case Op::PowInt:
    case Op::Cheb: return !is_sum(*a) || in.n <= 1;
    default: return true;
  }
}

// The expansion of one instruction from its operands' (absent where an
// operand has none), or none where it is not a polynomial of x, y and z or
// would not keep the written form's accuracy.
Expanded expand(const Instruction& in, const std::vector<Expanded>& poly) {
  const Expanded* a = ir::arity(in.op) >= 1 ? &poly[in.a] : nullptr;
  const Expanded* b = ir::arity(in.op) == 2 ? &poly[in.b] : nullptr;
  if ((a && !*a) || (b && !*b) || !keeps_conditioning(in, a, b)) return std::nullopt;
  switch (in.op) {
    case Op::Const: return constant_polynomial(in.value);
    case Op::Var: return Polynomial{{Key{1} << (16 * in.n), 1.0}};
    case Op::Add: return sum(**a, **b, 1.0);
    case Op::Sub: return sum(**a, **b, -1.0);
    case Op::Neg: return sum({}, **a, -1.0);
    case Op::Mul: return product(**a, **b);
    case Op::Div:
      if ((*b)->size() != 1 || (*b)->front().key != 0) return std::nullopt;
      return product(**a, {{0, 1 / (*b)->front().c}});
    case Op::PowInt: return in.n >= 0 ? power(**a, in.n) : std::nullopt;
    case Op::Cheb: return chebyshev(**a, in.n);
    default: return std::nullopt;
  }
}

// Each instruction's expansion, kept only where it is a root: a polynomial
// used by an instruction that is not one, or an output of the tape. Others
// are dropped once their last user is expanded.
struct Expansion {
  std::vector<Expanded> poly;
  std::vector<bool> root;
};

Expansion expand_tape(const ir::Tape& tape) {
  const auto code = tape.instructions();
  std::vector<std::uint32_t> uses(code.size(), 0);
  for (const Instruction& in : code) {
    const OperandSlots ops = operand_slots(in);
    for (int i = 0; i < ops.count; ++i) ++uses[ops.slot[i]];
  }
  for (std::uint32_t o : tape.outputs()) ++uses[o];
  Expansion e{std::vector<Expanded>(code.size()), std::vector<bool>(code.size(), false)};
  for (std::size_t k = 0; k < code.size(); ++k) {
    e.poly[k] = expand(code[k], e.poly);
    const OperandSlots ops = operand_slots(code[k]);
    for (int i = 0; i < ops.count; ++i) {
      const std::uint32_t s = ops.slot[i];
      if (!e.poly[k] && e.poly[s]) e.root[s] = true;
      if (--uses[s] == 0 && !e.root[s]) e.poly[s].reset();
    }
  }
  for (std::uint32_t o : tape.outputs()) e.root[o] = e.poly[o].has_value();
  return e;
}

// ---- Emitting scalar code.

class Lowering {
 public:
  std::uint32_t emit(Instruction in) {
    program_.instructions.push_back(in);
    return static_cast<std::uint32_t>(program_.instructions.size() - 1);
  }
  std::uint32_t constant(double v) {
    auto [at, is_new] = constants_.try_emplace(std::bit_cast<std::uint64_t>(v), 0);
    if (is_new) at->second = emit(Instruction{Op::Const, 0, 0, 0, v});
    return at->second;
  }
  std::uint32_t variable(int v) {
    auto [at, is_new] = variables_.try_emplace(v, 0);
    if (is_new) at->second = emit(Instruction{Op::Var, 0, 0, v, 0});
    return at->second;
  }
  std::uint32_t binary(Op op, std::uint32_t a, std::uint32_t b) { return emit(Instruction{op, a, b, 0, 0}); }
  std::uint32_t fma(std::uint32_t a, std::uint32_t b, std::uint32_t c) {
    return emit(Instruction{Op::Mul, a, b, static_cast<int>(c + 1), 0});
  }
  bool is_one(std::uint32_t s) const {
    const Instruction& in = program_.instructions[s];
    return in.op == Op::Const && in.value == 1.0;
  }
  // a * b, or b where a is the constant 1.
  std::uint32_t times(std::uint32_t a, std::uint32_t b) { return is_one(a) ? b : binary(Op::Mul, a, b); }

  // a^n by squaring, sharing the powers already made; 1 / a^|n| for n < 0.
  std::uint32_t pow_int(std::uint32_t a, int n) {
    if (n == 0) return constant(1.0);
    if (n < 0) return binary(Op::Div, constant(1.0), pow_int(a, -n));
    if (n == 1) return a;
    auto known = powers_.find({a, n});
    if (known != powers_.end()) return known->second;
    const std::uint32_t r = n % 2 == 0 ? binary(Op::Mul, pow_int(a, n / 2), pow_int(a, n / 2))
                                       : binary(Op::Mul, pow_int(a, n - 1), a);
    powers_.emplace(std::pair{a, n}, r);
    return r;
  }

  // T_n(a): Horner in a^2 up to max_horner_chebyshev_order, past it
  // T_{k+1} = (2a) T_k - T_{k-1}.
  std::uint32_t chebyshev(std::uint32_t a, int n) {
    if (n <= max_horner_chebyshev_order) {
      const int first = 0;
      return horner(chebyshev_polynomial(n), std::span(&first, 1), {a, 0, 0});
    }
    const std::uint32_t twice = binary(Op::Mul, constant(2.0), a);
    std::uint32_t previous = constant(1.0), current = a;
    for (int k = 1; k < n; ++k) previous = std::exchange(current, binary(Op::Sub, binary(Op::Mul, twice, current), previous));
    return current;
  }

  // p in Horner form in the variables `order` (outermost first), variable v
  // being slot at[v]: p = sum_i q_i v^e_i over e_1 > ... > e_m is
  // (...(q_1 v^(e_1 - e_2) + q_2) ...) v^e_m, with the q_i in the
  // variables after v, and each step one fused multiply-add.
  std::uint32_t horner(const Polynomial& p, std::span<const int> order, const std::array<std::uint32_t, 3>& at) {
    if (p.empty()) return constant(0.0);
    if (order.empty()) return constant(p.front().c);  // only the constant term is left
    const int v = order.front();
    std::map<int, Polynomial, std::greater<>> groups;
    for (const Term& t : p) groups[exponent(t.key, v)].push_back({without(t.key, v), t.c});
    std::uint32_t h = 0;
    int previous = -1;
    for (const auto& [e, q] : groups) {
      const std::uint32_t coefficient = horner(q, order.subspan(1), at);
      h = previous < 0 ? coefficient : fma(h, pow_int(at[static_cast<std::size_t>(v)], previous - e), coefficient);
      previous = e;
    }
    return previous == 0 ? h : times(h, pow_int(at[static_cast<std::size_t>(v)], previous));
  }

  // A tape instruction, its operands at slot[]: integer powers and T_n
  // expanded, the rest copied.
  std::uint32_t lower(const Instruction& in, const std::vector<std::uint32_t>& slot) {
    Instruction copy = in;
    copy.a = ir::arity(in.op) >= 1 ? slot[in.a] : 0;
    copy.b = ir::arity(in.op) >= 2 ? slot[in.b] : 0;
    switch (in.op) {
      case Op::Const: return constant(in.value);
      case Op::Var: return variable(in.n);
      case Op::PowInt: return pow_int(copy.a, in.n);
      case Op::Cheb: return chebyshev(copy.a, in.n);
      default: return emit(copy);
    }
  }

  // The instructions that compute (all but constants and variables).
  std::size_t arithmetic() const {
    return static_cast<std::size_t>(std::count_if(program_.instructions.begin(), program_.instructions.end(),
                                                  [](const Instruction& in) { return ir::arity(in.op) > 0; }));
  }

  ScalarProgram& program() { return program_; }

 private:
  ScalarProgram program_;
  std::map<std::uint64_t, std::uint32_t> constants_;
  std::map<int, std::uint32_t> variables_;
  std::map<std::pair<std::uint32_t, int>, std::uint32_t> powers_;
};

// The Horner form of p into `lowering`, in the given order of variables.
std::uint32_t emit_horner(Lowering& lowering, const Polynomial& p, std::span<const int> order) {
  std::array<std::uint32_t, 3> at{};
  for (int v : order) at[static_cast<std::size_t>(v)] = lowering.variable(v);
  return lowering.horner(p, order, at);
}

struct HornerPlan {
  std::vector<int> order;
  std::size_t cost;
};

// The order of p's variables whose Horner form takes fewest instructions.
HornerPlan best_order(const Polynomial& p) {
  HornerPlan best{{}, SIZE_MAX};
  std::vector<int> order;
  for (int v = 0; v < 3; ++v) {
    if (std::any_of(p.begin(), p.end(), [v](const Term& t) { return exponent(t.key, v) > 0; })) order.push_back(v);
  }
  do {
    Lowering trial;
    emit_horner(trial, p, order);
    if (trial.arithmetic() < best.cost) best = {order, trial.arithmetic()};
  } while (std::next_permutation(order.begin(), order.end()));
  return best;
}

// How many instructions the tape's own form of instruction `root` takes,
// with everything it uses.
std::size_t tape_form_cost(std::span<const Instruction> code, std::uint32_t root) {
  std::vector<std::uint32_t> cone, stack = {root};
  std::map<std::uint32_t, bool> seen;
  while (!stack.empty()) {
    const std::uint32_t k = stack.back();
    stack.pop_back();
    if (!seen.emplace(k, true).second) continue;
    cone.push_back(k);
    const OperandSlots ops = operand_slots(code[k]);
    for (int i = 0; i < ops.count; ++i) stack.push_back(ops.slot[i]);
  }
  std::sort(cone.begin(), cone.end());
  Lowering trial;
  std::vector<std::uint32_t> slot(root + 1, 0);
  for (std::uint32_t k : cone) slot[k] = trial.lower(code[k], slot);
  return trial.arithmetic();
}

}  // namespace

OperandSlots operand_slots(const Instruction& in) {
  OperandSlots s;
  if (ir::arity(in.op) >= 1) s.slot[static_cast<std::size_t>(s.count++)] = in.a;
  if (ir::arity(in.op) == 2) s.slot[static_cast<std::size_t>(s.count++)] = in.b;
  if (is_fused_multiply_add(in)) s.slot[static_cast<std::size_t>(s.count++)] = addend_slot(in);
  return s;
}

ScalarProgram lower_to_scalar(const ir::Tape& tape) {
  const auto code = tape.instructions();
  const Expansion expansion = expand_tape(tape);
  // The roots whose Horner form is shorter, with their order of variables.
  std::vector<std::optional<std::vector<int>>> rewritten(code.size());
  for (std::uint32_t k = 0; k < code.size(); ++k) {
    if (!expansion.root[k] || ir::arity(code[k].op) == 0) continue;
    HornerPlan plan = best_order(*expansion.poly[k]);
    if (plan.cost < tape_form_cost(code, k)) rewritten[k] = std::move(plan.order);
  }
  // What the outputs need: a rewritten root needs only the variables.
  std::vector<bool> needed(code.size(), false);
  for (std::uint32_t o : tape.outputs()) needed[o] = true;
  for (std::size_t k = code.size(); k-- > 0;) {
    if (!needed[k] || rewritten[k]) continue;
    const OperandSlots ops = operand_slots(code[k]);
    for (int i = 0; i < ops.count; ++i) needed[ops.slot[i]] = true;
  }
  Lowering lowering;
  std::vector<std::uint32_t> slot(code.size(), 0);
  for (std::size_t k = 0; k < code.size(); ++k) {
    if (!needed[k]) continue;
    slot[k] = rewritten[k] ? emit_horner(lowering, *expansion.poly[k], *rewritten[k]) : lowering.lower(code[k], slot);
  }
  ScalarProgram& program = lowering.program();
  for (std::uint32_t out : tape.outputs()) program.outputs.push_back(slot[out]);
  return std::move(program);
}

void interpret_scalar(const ScalarProgram& program, double x, double y, double z, std::span<double> slots,
                      std::span<double> out) {
  const double point[3] = {x, y, z};
  for (std::size_t i = 0; i < program.instructions.size(); ++i) {
    const Instruction& in = program.instructions[i];
    if (in.op == Op::Const) slots[i] = in.value;
    else if (in.op == Op::Var) slots[i] = point[in.n];
    else if (is_fused_multiply_add(in)) slots[i] = std::fma(slots[in.a], slots[in.b], slots[addend_slot(in)]);
    else slots[i] = ir::apply(in.op, slots[in.a], slots[in.b], in.n);
  }
  for (std::size_t k = 0; k < program.outputs.size(); ++k) out[k] = slots[program.outputs[k]];
}

}  // namespace isocloud::codegen
