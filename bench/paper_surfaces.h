// The surfaces of the paper's Tables I-III, in the order of its tables.
#pragma once

#include <string>
#include <vector>

namespace isocloud::bench {

inline const std::vector<std::string>& paper_surfaces() {
  static const std::vector<std::string> names = {"mitre", "cyclide", "steiner", "chmutov8",
                                                 "bohemian-star", "boy", "chmutov14"};
  return names;
}

// The paper's surfaces and, for comparison, the Chebyshev ones written out as
// polynomials (how the paper's evaluators saw them).
inline const std::vector<std::string>& comparison_surfaces() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> all = paper_surfaces();
    all.insert(all.end(), {"chmutov8-expanded", "chmutov14-expanded"});
    return all;
  }();
  return names;
}

}  // namespace isocloud::bench
