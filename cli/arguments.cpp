#include "arguments.h"

namespace isocloud::cli {

namespace {

bool is_formula_with_leading_minus(const std::string& word) {
  if (word.size() < 2 || word[0] != '-' || word[1] == '-' || word[1] == 'D') return false;
  const bool starts_like_number = (word[1] >= '0' && word[1] <= '9') || word[1] == '.' || word[1] == '(';
  return starts_like_number || word.find_first_of("^*/+() ") != std::string::npos;
}

}  // namespace

std::vector<std::string> protect_formulas(int argc, const char* const* argv) {
  std::vector<std::string> words;
  for (int i = 1; i < argc; ++i) {
    const std::string word = argv[i];
    words.push_back(is_formula_with_leading_minus(word) ? " " + word : word);
  }
  return words;
}

}  // namespace isocloud::cli
