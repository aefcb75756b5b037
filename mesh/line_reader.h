// line_reader: line-by-line tokenising of text mesh files (OBJ, OFF) with line numbers,
// so every parse error can say "FILE:LINE: what is wrong".
#pragma once

#include "mesh/mesh_io.h"

#include <istream>
#include <string>
#include <string_view>
#include <vector>

namespace subdiv {

// One-line error "name:line: message" (": line" left out when line <= 0).
MeshError mesh_error(const std::string& name, int line, const std::string& message);

class LineReader {
 public:
  //! first_line: lines already read from the stream (a header read apart), so numbers stay the file's.
  LineReader(std::istream& in, std::string name, int first_line = 0)
      : in_(in), name_(std::move(name)), line_(first_line) {}

  // Next line split into whitespace-separated tokens, text after '#' dropped. Returns
  // false at end of file. Throws on bytes that cannot be in a text file (NUL, control
  // characters other than tab/CR/LF/FF/VT), which is how binary garbage is caught.
  bool next(std::vector<std::string_view>& tokens);

  int line() const { return line_; }
  const std::string& name() const { return name_; }
  bool saw_any_byte() const { return any_byte_; }
  [[noreturn]] void fail(const std::string& message) const { throw mesh_error(name_, line_, message); }

  // Finite double / int from a whole token, or fail() naming `what`.
  double to_double(std::string_view token, const char* what) const;
  long long to_int(std::string_view token, const char* what) const;
  // A vertex coordinate: finite and at most kMaxCoordinate in magnitude (mesh_io.h).
  double to_coordinate(std::string_view token) const;

 private:
  std::istream& in_;
  std::string name_;
  std::string buffer_;
  int line_ = 0;
  bool any_byte_ = false;
};

}  // namespace subdiv
