#include "core/records.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>

#include "core/error.hpp"

namespace lq::record_syntax {

std::vector<std::string> words(const std::string& line) {
  std::istringstream in(line);
  std::vector<std::string> out;
  for (std::string w; in >> w;) out.push_back(w);
  return out;
}

std::string keyword(const std::string& line) {
  std::istringstream in(line);
  std::string first;
  in >> first;
  return first;
}

std::string format(double x) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.17g", x);
  return buffer;
}

double number(const std::string& word, const std::string& where) {
  char* end = nullptr;
  const double value = std::strtod(word.c_str(), &end);
  if (end == word.c_str() || *end != '\0' || !std::isfinite(value))
    throw InputError(where + ": '" + word + "' is not a number");
  return value;
}

std::vector<std::string> without(const std::vector<std::string>& lines, std::initializer_list<const char*> keywords) {
  std::vector<std::string> kept;
  for (const std::string& line : lines) {
    const std::string k = keyword(line);
    bool drop = false;
    for (const char* dropped : keywords) drop = drop || k == dropped;
    if (!drop) kept.push_back(line);
  }
  return kept;
}

}  // namespace lq::record_syntax
