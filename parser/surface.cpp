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

using ParameterValues = std::vector<std::pair<std::string, std::optional<double>>>;

namespace {

// Each parameter's value in declaration order: given(name) where it has one,
// else the default, which may use the parameters before it.
template <class Given>
ParameterValues resolve_parameters(const Surface& surface, Given&& given) {
  ParameterValues values;
  Environment earlier;
  for (const ParameterDecl& p : surface.parameters) {
    std::optional<double> value = given(p.name);
    if (!value && p.value) value = parse_constant(surface.text, p.value->begin, p.value->end, earlier);
    earlier.parameters[p.name] = value;
    values.emplace_back(p.name, value);
  }
  return values;
}

ir::NodeId parse_with(const Surface& surface, ir::Graph& graph, const ParameterValues& values, Environment environment) {
  environment.parameters.clear();
  for (const auto& [name, value] : values) environment.parameters[name] = value;
  return parse_formula(graph, surface.text, environment, surface.formula.begin, surface.formula.end);
}

}  // namespace

ParameterValues parameter_values(const Surface& surface, const std::vector<Override>& overrides) {
  for (const Override& o : overrides) {
    bool known = false;
    for (const ParameterDecl& p : surface.parameters) known = known || p.name == o.name;
    if (!known) {
      throw FormulaError(o.text, {0, o.name.size()},
                         "surface '" + surface.name + "' has no parameter '" + o.name + "' (" +
                             parameter_list(surface) + ")");
    }
  }
  return resolve_parameters(surface, [&](const std::string& name) -> std::optional<double> {
    const Override* o = find_override(overrides, name);
    if (!o) return std::nullopt;
    return parse_constant(o->text, o->value.begin, o->value.end, Environment{});
  });
}

ir::NodeId build(const Surface& surface, ir::Graph& graph, const std::vector<Override>& overrides,
                 const SurfaceLibrary* library) {
  Environment environment;
  environment.library = library;
  if (!surface.name.empty()) environment.enclosing.push_back(surface.name);
  return parse_with(surface, graph, parameter_values(surface, overrides), std::move(environment));
}

ir::NodeId build_inside(const Surface& surface, ir::Graph& graph, const Environment& enclosing) {
  const ParameterValues values = resolve_parameters(surface, [&](const std::string& name) -> std::optional<double> {
    const auto it = enclosing.parameters.find(name);
    return it == enclosing.parameters.end() ? std::nullopt : it->second;
  });
  Environment environment = enclosing;
  environment.enclosing.push_back(surface.name);
  return parse_with(surface, graph, values, std::move(environment));
}

}  // namespace isocloud::parser
