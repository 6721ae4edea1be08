// Words and numbers of the plain-text sidecar records (docs/FORMATS.md): one
// spelling for every stage that writes or reads them.
#pragma once

#include <initializer_list>
#include <string>
#include <vector>

namespace lq::record_syntax {

// The whitespace-separated words of a record line.
std::vector<std::string> words(const std::string& line);
// Its first word, or "" for a blank line.
std::string keyword(const std::string& line);
// A double as "%.17g": read back, it is the same double.
std::string format(double x);
// A finite number, the whole word; throws InputError("<where>: '<word>' is not a number").
double number(const std::string& word, const std::string& where);
// `lines` without the records whose keyword is one of `keywords`.
std::vector<std::string> without(const std::vector<std::string>& lines, std::initializer_list<const char*> keywords);

}  // namespace lq::record_syntax
