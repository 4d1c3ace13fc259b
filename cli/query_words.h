// The viewer's HTTP requests read as command lines: a query such as
// "surface=steiner&depth=10&p.a=2&prune=0" becomes the words
// "--depth=10 --define=a=2 --no-prune -- steiner", which the options of
// `isocloud points` (or `render`) then parse, so that a request and the
// command it mirrors accept the same values and give the same answer.
#pragma once

#include <map>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace isocloud::cli {

// A request the server refuses (HTTP 400), with a message saying why.
struct BadRequest : std::runtime_error {
  using std::runtime_error::runtime_error;
};

using QueryPairs = std::vector<std::pair<std::string, std::string>>;

// The query of a request target ("/cloud.ply?a=1&b=x%2By"), as (name,
// value) pairs in their order, percent-decoded, '+' read as a space.
// Throws BadRequest for a malformed escape.
QueryPairs query_pairs(std::string_view target);

// How one query name becomes words: `--option=VALUE`, or a flag given
// when the value is `when` (any other value but `otherwise` is refused).
struct QueryOption {
  std::string option;
  bool flag = false;
  std::string when = "1", otherwise = "0";
};
using QueryNames = std::map<std::string, QueryOption, std::less<>>;

// The names of a cloud request (GET /cloud.ply), as `isocloud points` has them.
const QueryNames& cloud_query_names();
// Those and the view's, as `isocloud render` has them (GET /render.png).
const QueryNames& image_query_names();

// The words for `pairs`: `surface` (required) is the formula argument,
// `p.NAME=VALUE` gives a parameter (--define), `width` and `height` make
// --size, and every other name must be one of `names`; names in `skipped`
// are left out. Throws BadRequest naming an unknown or missing name.
std::vector<std::string> query_words(const QueryPairs& pairs, const QueryNames& names,
                                     const std::vector<std::string_view>& skipped = {});

// The value of `name` in `pairs` (its last), or empty.
std::string query_value(const QueryPairs& pairs, std::string_view name);

}  // namespace isocloud::cli
