// "Did you mean ...?" for misspelt names.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace isocloud::parser {

// The candidate closest to `name` by edit distance (insertions, deletions,
// substitutions and swaps of neighbours), if it is close enough to be a
// plausible misspelling. Single-letter names get no suggestion.
std::optional<std::string> nearest_name(std::string_view name, const std::vector<std::string>& candidates);

}  // namespace isocloud::parser
