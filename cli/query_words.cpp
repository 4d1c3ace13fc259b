#include "query_words.h"

#include <algorithm>
#include <optional>

namespace isocloud::cli {

namespace {

int hex_digit(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

std::string decoded(std::string_view text) {
  std::string out;
  for (std::size_t i = 0; i < text.size(); ++i) {
    if (text[i] == '+') {
      out += ' ';
    } else if (text[i] != '%') {
      out += text[i];
    } else {
      const int high = i + 2 < text.size() ? hex_digit(text[i + 1]) : -1;
      const int low = high >= 0 ? hex_digit(text[i + 2]) : -1;
      if (low < 0) throw BadRequest("malformed %-escape in the query: '" + std::string(text) + "'");
      out += static_cast<char>(high * 16 + low);
      i += 2;
    }
  }
  return out;
}

QueryNames with_view_names(QueryNames names) {
  for (const char* name : {"clip", "clip_box", "color_range", "explode", "fov", "aa", "splat", "front", "back", "singular",
                           "background", "renderer", "eps", "frame", "distance"}) {
    std::string option = std::string("--") + name;
    std::replace(option.begin(), option.end(), '_', '-');
    names[name] = {option};
  }
  names["view"] = {"--view"};
  names["eye"] = {"--look-from"};
  names["target"] = {"--look-at"};
  names["orthographic"] = {"--orthographic", true};
  return names;
}

}  // namespace

QueryPairs query_pairs(std::string_view target) {
  QueryPairs pairs;
  const std::size_t question = target.find('?');
  if (question == std::string_view::npos) return pairs;
  std::string_view query = target.substr(question + 1);
  while (!query.empty()) {
    const std::size_t amp = std::min(query.find('&'), query.size());
    const std::string_view pair = query.substr(0, amp);
    query.remove_prefix(std::min(amp + 1, query.size()));
    if (pair.empty()) continue;
    const std::size_t eq = std::min(pair.find('='), pair.size());
    pairs.emplace_back(decoded(pair.substr(0, eq)), decoded(pair.substr(std::min(eq + 1, pair.size()))));
  }
  return pairs;
}

const QueryNames& cloud_query_names() {
  static const QueryNames names = {
      {"box", {"--box"}},          {"region", {"--region"}}, {"half_space", {"--half-space"}},       {"depth", {"--depth"}},
      {"test", {"--test"}},        {"prune", {"--no-prune", true, "0", "1"}},
      {"render_point", {"--render-point"}}, {"closeness", {"--closeness"}}, {"max_points", {"--max-points"}},
      {"intersect", {"--intersect"}}, {"show", {"--show", true}},   {"contour", {"--contour"}},
      {"levels", {"--levels"}},    {"every", {"--every"}},         {"contour_space", {"--contour-space"}},
      {"color_by", {"--color-by"}}, {"only", {"--only"}},
  };
  return names;
}

const QueryNames& image_query_names() {
  static const QueryNames names = [] {
    QueryNames n = with_view_names(cloud_query_names());
    n.erase("only");
    n.erase("region");
    n.erase("half_space");
    return n;
  }();
  return names;
}

std::vector<std::string> query_words(const QueryPairs& pairs, const QueryNames& names,
                                     const std::vector<std::string_view>& skipped) {
  std::vector<std::string> words;
  std::optional<std::string> surface;
  std::string width, height;
  for (const auto& [name, value] : pairs) {
    if (std::find(skipped.begin(), skipped.end(), name) != skipped.end()) continue;
    if (name == "surface") {
      surface = value;
    } else if (name.starts_with("p.") && name.size() > 2) {
      words.push_back("--define=" + name.substr(2) + "=" + value);
    } else if (name == "width" || name == "height") {
      (name == "width" ? width : height) = value;
    } else if (const auto found = names.find(name); found == names.end()) {
      throw BadRequest("unknown query parameter '" + name + "'");
    } else if (!found->second.flag) {
      words.push_back(found->second.option + "=" + value);
    } else if (value == found->second.when) {
      words.push_back(found->second.option);
    } else if (value != found->second.otherwise) {
      throw BadRequest(name + "=" + value + ": expected " + found->second.when + " or " + found->second.otherwise);
    }
  }
  if (!width.empty() || !height.empty()) {
    if (names.find("fov") == names.end()) throw BadRequest("width and height are for images");
    words.push_back("--size=" + (width.empty() ? height : width) + "x" + (height.empty() ? width : height));
  }
  if (!surface || surface->empty()) throw BadRequest("the query names no surface (surface=NAME or a formula)");
  words.push_back("--");
  words.push_back(*surface);
  return words;
}

std::string query_value(const QueryPairs& pairs, std::string_view name) {
  std::string value;
  for (const auto& [n, v] : pairs) {
    if (n == name) value = v;
  }
  return value;
}

}  // namespace isocloud::cli
