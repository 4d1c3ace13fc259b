#include "isocloud/parser/surface_file.h"

#include <cstring>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>

#include "isocloud/parser/parser.h"
#include "isocloud/parser/suggest.h"

namespace isocloud::parser {

namespace {

bool is_space(char c) { return c == ' ' || c == '\t' || c == '\r'; }

Span trim(const std::string& text, Span s) {
  while (s.begin < s.end && is_space(text[s.begin])) ++s.begin;
  while (s.end > s.begin && is_space(text[s.end - 1])) --s.end;
  return s;
}

bool valid_surface_name(std::string_view name) {
  if (name.empty()) return false;
  for (char c : name) {
    if (!((c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '-' || c == '_')) return false;
  }
  return true;
}

// Numbers separated by spaces or commas; each may be a constant expression without spaces.
std::vector<double> separated_numbers(const SourcePtr& source, Span value) {
  const std::string& text = source->text;
  std::vector<double> out;
  std::size_t i = value.begin;
  while (i < value.end) {
    while (i < value.end && (is_space(text[i]) || text[i] == ',')) ++i;
    std::size_t j = i;
    while (j < value.end && !is_space(text[j]) && text[j] != ',') ++j;
    if (j > i) out.push_back(parse_constant(source, i, j, Environment{}));
    i = j;
  }
  return out;
}

class HeaderReader {
 public:
  HeaderReader(const SourcePtr& source, Surface& surface) : source_(source), text_(source->text), surface_(surface) {}

  // Reads header lines up to the `---` line; returns the offset after it.
  std::size_t run() {
    std::size_t line = 0;
    std::string* continued = nullptr;  // the text value that an indented line extends
    while (line < text_.size()) {
      std::size_t stop = text_.find('\n', line);
      if (stop == std::string::npos) stop = text_.size();
      const Span content = trim(text_, {line, stop});
      const std::string_view body(text_.data() + content.begin, content.end - content.begin);
      if (body == "---") return stop;
      if (!body.empty() && body[0] != '#') {
        if (is_space(text_[line]) && continued != nullptr) {
          *continued += " " + std::string(body);
        } else {
          continued = entry(content);
        }
      }
      line = stop + 1;
    }
    throw FormulaError(source_, {text_.size(), text_.size()}, "missing the line '---' that starts the formula");
  }

 private:
  std::string text(Span s) const { return text_.substr(s.begin, s.end - s.begin); }

  // One `key: value` line; returns the string a continuation line would extend.
  std::string* entry(Span line) {
    const std::size_t colon = text_.find(':', line.begin);
    if (colon == std::string::npos || colon >= line.end)
      throw FormulaError(source_, line, "expected 'key: value' or the line '---'");
    const Span key_span = trim(text_, {line.begin, colon});
    const Span value = trim(text_, {colon + 1, line.end});
    const std::string key = text(key_span);
    // Every key but param says one thing once: a second would silently win.
    if (key != "param" && !given_.insert(key).second)
      throw FormulaError(source_, key_span, "'" + key + "' is given twice in the header");
    if (key == "name") {
      surface_.name = text(value);
      if (!valid_surface_name(surface_.name))
        throw FormulaError(source_, value, "a surface name uses only a-z, 0-9, '-' and '_'");
      return nullptr;
    }
    if (key == "title") return &(surface_.title = text(value));
    if (key == "description") return &(surface_.description = text(value));
    if (key == "source") return &(surface_.reference = text(value));
    if (key == "box" || key == "view" || key == "param") {
      if (key == "box") box(value);
      if (key == "view") view(value);
      if (key == "param") parameter(value);
      return nullptr;
    }
    std::string message = "unknown key '" + key + "'";
    const std::vector<std::string> keys = {"name", "title", "description", "source", "box", "view", "param"};
    if (const auto near = nearest_name(key, keys)) message += "; did you mean '" + *near + "'?";
    throw FormulaError(source_, key_span, message);
  }

  std::vector<double> numbers(Span value) const { return separated_numbers(source_, value); }

  void box(Span value) { surface_.box = parse_box(source_, value); }

  void view(Span value) {
    const std::vector<double> v = numbers(value);
    if (v.size() != 2) throw FormulaError(source_, value, "a view is 'azimuth elevation', in degrees");
    surface_.view = View{v[0], v[1]};
  }

  void parameter(Span value) {
    const std::size_t equals = text_.find('=', value.begin);
    const Span name = trim(text_, {value.begin, equals < value.end ? equals : value.end});
    const std::string id = text(name);
    if (!is_identifier(id)) throw FormulaError(source_, name, "expected 'param: name = value' or 'param: name'");
    if (is_reserved_name(id)) throw FormulaError(source_, name, "'" + id + "' is a built-in name, not a parameter");
    for (const ParameterDecl& p : surface_.parameters) {
      if (p.name == id) throw FormulaError(source_, name, "parameter '" + id + "' is declared twice");
    }
    ParameterDecl decl{id, name, std::nullopt};
    if (equals < value.end) decl.value = trim(text_, {equals + 1, value.end});
    surface_.parameters.push_back(decl);
  }

  const SourcePtr& source_;
  const std::string& text_;
  Surface& surface_;
  std::set<std::string> given_;
};

// Refuses a second `---` line, which the formula would read as minus signs.
void check_single_separator(const SourcePtr& source, std::size_t formula_begin) {
  const std::string& text = source->text;
  for (std::size_t line = formula_begin; line < text.size();) {
    std::size_t stop = text.find('\n', line);
    if (stop == std::string::npos) stop = text.size();
    const Span content = trim(text, {line, stop});
    if (std::string_view(text).substr(content.begin, content.end - content.begin) == "---")
      throw FormulaError(source, content, "a second '---' line: a surface file has one header, then its formula");
    line = stop + 1;
  }
}

}  // namespace

Box parse_box(const SourcePtr& source, Span value) {
  const std::vector<double> v = separated_numbers(source, value);
  if (v.size() != 2 && v.size() != 6)
    throw FormulaError(source, value, "a box is 'lo hi' (a cube) or 'x0 x1 y0 y1 z0 z1'");
  Box box;
  for (std::size_t axis = 0; axis < 3; ++axis) {
    const std::size_t k = v.size() == 2 ? 0 : 2 * axis;
    box.lo[axis] = v[k];
    box.hi[axis] = v[k + 1];
    if (!(v[k] < v[k + 1])) throw FormulaError(source, value, "each lower bound of the box must be below its upper bound");
  }
  return box;
}

Surface parse_surface_file(const SourcePtr& text, const std::string& default_name) {
  Surface surface;
  surface.text = text;
  const std::size_t formula_begin = HeaderReader(text, surface).run();
  check_single_separator(text, formula_begin);
  surface.formula = {formula_begin, text->text.size()};
  if (surface.name.empty()) surface.name = default_name;
  return surface;
}

Surface read_surface_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read surface file '" + path.string() + "': " + std::strerror(errno));
  std::ostringstream contents;
  contents << in.rdbuf();
  return parse_surface_file(make_source(path.string(), contents.str()), path.stem().string());
}

}  // namespace isocloud::parser
