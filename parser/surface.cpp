#include "isocloud/parser/surface.h"

#include "isocloud/parser/parser.h"

namespace isocloud::parser {

Override parse_override(std::string_view assignment) {
  const SourcePtr text = make_source("-D", std::string(assignment));
  const std::size_t equals = assignment.find('=');
  if (equals == std::string_view::npos)
    throw FormulaError(text, {0, assignment.size()}, "expected name=value after -D");
  const std::string name(assignment.substr(0, equals));
  if (!is_identifier(name)) throw FormulaError(text, {0, equals}, "'" + name + "' is not a parameter name");
  if (is_reserved_name(name))
    throw FormulaError(text, {0, equals}, "'" + name + "' is a built-in name, not a parameter");
  return Override{name, text, {equals + 1, assignment.size()}};
}

Surface formula_surface(std::string formula, const std::vector<Override>& overrides) {
  Surface surface;
  surface.text = make_source("formula", std::move(formula));
  surface.formula = {0, surface.text->text.size()};
  for (const Override& o : overrides) {
    bool declared = false;
    for (const ParameterDecl& p : surface.parameters) declared = declared || p.name == o.name;
    if (!declared) surface.parameters.push_back(ParameterDecl{o.name, {}, std::nullopt});
  }
  return surface;
}

namespace {

std::string parameter_list(const Surface& surface) {
  if (surface.parameters.empty()) return "it has none";
  std::string list = "its parameters:";
  for (const ParameterDecl& p : surface.parameters) list += " " + p.name;
  return list;
}

const Override* find_override(const std::vector<Override>& overrides, const std::string& name) {
  const Override* found = nullptr;
  for (const Override& o : overrides) {
    if (o.name == name) found = &o;  // the last one given wins
  }
  return found;
}

}  // namespace

std::vector<std::pair<std::string, std::optional<double>>> parameter_values(
    const Surface& surface, const std::vector<Override>& overrides) {
  for (const Override& o : overrides) {
    bool known = false;
    for (const ParameterDecl& p : surface.parameters) known = known || p.name == o.name;
    if (!known) {
      throw FormulaError(o.text, {0, o.name.size()},
                         "surface '" + surface.name + "' has no parameter '" + o.name + "' (" +
                             parameter_list(surface) + ")");
    }
  }
  std::vector<std::pair<std::string, std::optional<double>>> values;
  Environment earlier;
  for (const ParameterDecl& p : surface.parameters) {
    std::optional<double> value;
    if (const Override* o = find_override(overrides, p.name)) {
      value = parse_constant(o->text, o->value.begin, o->value.end, Environment{});
    } else if (p.value) {
      value = parse_constant(surface.text, p.value->begin, p.value->end, earlier);
    }
    earlier.parameters[p.name] = value;
    values.emplace_back(p.name, value);
  }
  return values;
}

ir::NodeId build(const Surface& surface, ir::Graph& graph, const std::vector<Override>& overrides) {
  Environment environment;
  for (auto& [name, value] : parameter_values(surface, overrides)) environment.parameters[name] = value;
  return parse_formula(graph, surface.text, environment, surface.formula.begin, surface.formula.end);
}

}  // namespace isocloud::parser
