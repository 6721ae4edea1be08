// Private to libquad/io: cursors over a file read into memory at once, the
// per-format readers and writers, and the checks they share. Every reader
// reports a problem through Cursor::fail, which names the file (and line).
#pragma once

#include <array>
#include <cstdint>
#include <cstring>
#include <ostream>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include "core/error.hpp"
#include "core/soup.hpp"

namespace lq::io {

// A read position in a whole file held in memory; text and binary helpers.
class Cursor {
 public:
  Cursor(std::string_view data, const std::string& name)
      : begin_(data.data()), p_(data.data()), end_(data.data() + data.size()), name_(name) {}

  const std::string& name() const { return name_; }
  bool at_end() const { return p_ >= end_; }
  std::size_t remaining() const { return p_ < end_ ? static_cast<std::size_t>(end_ - p_) : 0; }
  const char* position() const { return p_; }
  void advance(std::size_t n) { p_ += n; }

  // Throws InputError("<name>: line N: <cause>"), the line found by counting.
  [[noreturn]] void fail(const std::string& cause) const;
  // Same without a line number (binary data, whole-file problems).
  [[noreturn]] void fail_file(const std::string& cause) const;

  // --- text ---
  // Skips spaces, tabs and carriage returns on the current line.
  void skip_blanks() {
    while (p_ < end_ && (*p_ == ' ' || *p_ == '\t' || *p_ == '\r')) ++p_;
  }
  // Skips all whitespace including newlines.
  void skip_space() {
    while (p_ < end_ && is_space(*p_)) ++p_;
  }
  // Skips whitespace and '#' comments up to the next token.
  void skip_space_and_comments();
  bool at_line_end() {
    skip_blanks();
    return p_ >= end_ || *p_ == '\n';
  }
  // Moves past the next newline (or to the end).
  void next_line() {
    const void* nl = std::memchr(p_, '\n', remaining());
    p_ = nl ? static_cast<const char*>(nl) + 1 : end_;
  }
  // The rest of the current line without surrounding blanks; moves to the next line.
  std::string_view rest_of_line();
  // The next token of the current line, or empty at the line's end.
  std::string_view line_token();
  // The next token on any line, or empty at the end of the data.
  std::string_view token() {
    skip_space();
    return line_token();
  }
  // Numbers on the current line (fail when absent or malformed).
  double line_double();
  long long line_integer();
  // Numbers on any line.
  double next_double() {
    skip_space();
    return line_double();
  }
  long long next_integer() {
    skip_space();
    return line_integer();
  }
  // True and the value when the next token of the line is an integer.
  bool try_line_integer(long long& value);

  // --- binary ---
  void need(std::size_t bytes, const char* what) const;
  template <class T>
  T get(bool swap = false) {
    need(sizeof(T), "value");
    T value;
    char bytes[sizeof(T)];
    std::memcpy(bytes, p_, sizeof(T));
    if (swap)
      for (std::size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(bytes[i], bytes[sizeof(T) - 1 - i]);
    std::memcpy(&value, bytes, sizeof(T));
    p_ += sizeof(T);
    return value;
  }

  // A count read from the file, checked before anything is allocated for it:
  // non-negative and each item taking at least `min_bytes` of what is left.
  std::size_t checked_count(long long n, std::size_t min_bytes, const char* what) const;

  static bool is_space(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\f' || c == '\v'; }

 private:
  const char* begin_;
  const char* p_;
  const char* end_;
  std::string name_;
};

bool host_is_little_endian();
bool iequals(std::string_view a, std::string_view b);
// Case-insensitive prefix test.
bool starts_with(std::string_view text, std::string_view prefix);

// Turns per-face group numbers (-1: before any group) into soup.face_surface:
// faces without a group join a "default" group, appended after the named ones;
// when no face has a group, face_surface stays empty.
void assign_groups(MeshSoup& soup, const std::vector<int>& face_group, std::vector<std::string> names);

// Fails with "no triangles" when the soup has no face.
void require_faces(const MeshSoup& soup, const Cursor& in);

MeshSoup read_stl(std::string_view data, const std::string& name);
MeshSoup read_obj(std::string_view data, const std::string& name);
MeshSoup read_off(std::string_view data, const std::string& name);
MeshSoup read_ply(std::string_view data, const std::string& name);
MeshSoup read_msh(std::string_view data, const std::string& name);

void write_stl(std::ostream& out, const MeshSoup& soup, bool binary);
void write_obj(std::ostream& out, const MeshSoup& soup);
void write_off(std::ostream& out, const MeshSoup& soup);
void write_ply(std::ostream& out, const MeshSoup& soup, bool binary);
void write_msh(std::ostream& out, const MeshSoup& soup, bool binary);

// Text output helpers: shortest round-trip decimal form of a double.
void append_double(std::string& out, double x);
void append_int(std::string& out, long long x);
// Writes `text` to `out` and clears it once it holds at least `threshold`
// bytes (0: always), so that writers buffer in bounded chunks.
void drain(std::ostream& out, std::string& text, std::size_t threshold = 1 << 20);
// Writes values as text (space-separated, end_line() ends a record) or as
// little-endian binary (end_line() writes nothing): one writer for both forms.
class Emitter {
 public:
  Emitter(std::string& text, bool binary) : text_(text), binary_(binary), swap_(!host_is_little_endian()) {}
  template <class T>
  void put(T value) {
    if (binary_) {
      char bytes[sizeof(T)];
      std::memcpy(bytes, &value, sizeof(T));
      if (swap_)
        for (std::size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(bytes[i], bytes[sizeof(T) - 1 - i]);
      text_.append(bytes, sizeof(T));
      return;
    }
    if (!line_start_) text_ += ' ';
    line_start_ = false;
    if constexpr (std::is_floating_point<T>::value)
      append_double(text_, value);
    else
      append_int(text_, static_cast<long long>(value));
  }
  void end_line() {
    if (!binary_) text_ += '\n';
    line_start_ = true;
  }
  bool binary() const { return binary_; }

 private:
  std::string& text_;
  bool binary_, swap_;
  bool line_start_ = true;
};

// A distinct colour per surface id (a bijection of the id onto 24 bits), and
// the two label colours.
std::array<unsigned char, 3> surface_color(int id);
std::array<unsigned char, 3> label_color(int label);

// Checks the soup a writer gets (indices in range) so that no writer emits garbage.
void check_soup_for_writing(const MeshSoup& soup);

}  // namespace lq::io
