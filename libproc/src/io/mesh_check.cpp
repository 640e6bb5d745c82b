#include "mesh_check.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <string_view>
#include <vector>

#include "proc/core/error.hpp"
#include "proc/core/format.hpp"
#include "proc/core/memory.hpp"

namespace proc::io::detail {

namespace {

bool isSpace(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f'; }

struct Token {
  std::string_view text;
  std::size_t column;  // 0-based
};

// The lines of `text` one by one: number (from 1), offset of the line, and
// its whitespace-separated tokens.
class Lines {
 public:
  explicit Lines(std::string_view text) : text_(text) {}
  bool next() {
    if (pos_ > text_.size() || (pos_ == text_.size() && number_ > 0)) return false;
    start_ = pos_;
    std::size_t end = text_.find('\n', pos_);
    if (end == std::string_view::npos) end = text_.size();
    line_ = text_.substr(pos_, end - pos_);
    pos_ = end + 1;
    ++number_;
    tokens_.clear();
    std::size_t i = 0;
    while (i < line_.size()) {
      while (i < line_.size() && isSpace(line_[i])) ++i;
      if (i >= line_.size()) break;
      if (line_[i] == '#') break;  // a comment, to the end of the line
      std::size_t j = i;
      while (j < line_.size() && !isSpace(line_[j])) ++j;
      tokens_.push_back({line_.substr(i, j - i), i});
      i = j;
    }
    return true;
  }
  int number() const { return number_; }
  std::size_t start() const { return start_; }
  const std::vector<Token>& tokens() const { return tokens_; }
  /// Offset just after this line (its newline included).
  std::size_t end() const { return std::min(pos_, text_.size()); }

 private:
  std::string_view text_;
  std::string_view line_;
  std::size_t pos_ = 0, start_ = 0;
  int number_ = 0;
  std::vector<Token> tokens_;
};

[[noreturn]] void failAt(const std::string& path, int line, std::size_t column, const std::string& message) {
  throw Error(ErrorKind::kInput, FileLoc{path, line, int(column) + 1}, message);
}

bool finiteNumber(std::string_view token, double* out = nullptr) {
  if (token.empty() || token.size() > 400) return false;
  const std::string s(token);
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (end != s.c_str() + s.size() || !std::isfinite(v)) return false;
  if (out) *out = v;
  return true;
}

bool integer(std::string_view token, long long* out) {
  if (token.empty() || token.size() > 20) return false;
  const std::string s(token);
  char* end = nullptr;
  errno = 0;
  const long long v = std::strtoll(s.c_str(), &end, 10);
  if (end != s.c_str() + s.size() || errno == ERANGE) return false;
  *out = v;
  return true;
}

std::string shown(std::string_view token) {
  std::string s(token.substr(0, 40));
  for (char& c : s)
    if (static_cast<unsigned char>(c) < 0x20 || static_cast<unsigned char>(c) >= 0x7F) c = '?';
  return s;
}

void numbers(const std::string& path, int line, const std::vector<Token>& t, std::size_t from,
             std::size_t atLeast, const char* what) {
  if (t.size() < from + atLeast)
    failAt(path, line, t.back().column + t.back().text.size(),
           cat(what, " needs ", atLeast, " numbers, got ", t.size() - from));
  // OpenMesh's readers store floats: a larger double would become inf.
  for (std::size_t i = from; i < t.size(); ++i) {
    double v = 0;
    if (!finiteNumber(t[i].text, &v))
      failAt(path, line, t[i].column, cat("'", shown(t[i].text), "' is not a finite number"));
    if (std::abs(v) > double(std::numeric_limits<float>::max()))
      failAt(path, line, t[i].column, cat("'", shown(t[i].text), "' is beyond single precision (3.4e38)"));
  }
}

std::uint32_t u32le(const std::string& b, std::size_t at) {
  std::uint32_t v;
  std::memcpy(&v, b.data() + at, 4);
  return v;  // x86 and ARM Linux are little-endian, as STL is
}

}  // namespace

// ---- OBJ --------------------------------------------------------------------

MeshExpectation checkObj(std::string& text, const std::string& path, ProgressSink* sink) {
  Progress progress(sink, "check mesh", std::int64_t(text.size()));
  std::size_t reported = 0;
  std::uint64_t counts[3] = {0, 0, 0};  // v, vt, vn
  const char* names[3] = {"vertex", "texture coordinate", "normal"};
  const char* plurals[3] = {"vertices", "texture coordinates", "normals"};
  struct Use {
    std::uint64_t index = 0;
    int line = 0;
    std::size_t column = 0;
  } largest[3];
  std::uint64_t faces = 0;
  Lines l(text);
  while (l.next()) {
    if (l.start() - reported >= (std::size_t(1) << 20)) {
      progress.advance(std::int64_t(l.start() - reported));
      reported = l.start();
    }
    const auto& t = l.tokens();
    if (t.empty()) continue;
    const std::string_view key = t[0].text;
    if (key == "mtllib" || key == "usemtl") {
      text[l.start() + t[0].column] = '#';  // never opened: see the header
    } else if (key == "v") {
      numbers(path, l.number(), t, 1, 3, "a vertex");
      // "v x y z r g b": OpenMesh casts each colour × 255 to a byte, which
      // is undefined outside 0 … 1 (found by fuzz_mesh under UBSan).
      if (t.size() >= 7)
        for (std::size_t i = 4; i < 7; ++i) {
          double c = 0;
          finiteNumber(t[i].text, &c);
          if (!(c >= 0 && c <= 1))
            failAt(path, l.number(), t[i].column,
                   cat("vertex colour '", shown(t[i].text), "' is outside 0 … 1"));
        }
      ++counts[0];
    } else if (key == "vt") {
      numbers(path, l.number(), t, 1, 2, "a texture coordinate");
      ++counts[1];
    } else if (key == "vn") {
      numbers(path, l.number(), t, 1, 3, "a normal");
      ++counts[2];
    } else if (key == "f") {
      if (t.size() < 4)
        failAt(path, l.number(), t[0].column, cat("a face needs at least 3 vertices, got ", t.size() - 1));
      for (std::size_t i = 1; i < t.size(); ++i) {
        std::string_view rest = t[i].text;
        std::size_t column = t[i].column;
        for (int part = 0; part < 3 && !rest.empty(); ++part) {
          const std::size_t slash = rest.find('/');
          const std::string_view field = rest.substr(0, slash);
          if (!field.empty() || part == 0) {
            long long v = 0;
            if (!integer(field, &v) || v == 0)
              failAt(path, l.number(), column,
                     cat("'", shown(field), "' is not a ", names[part], " index (1, 2, … or -1, -2, …)"));
            if (v < 0) {
              if (std::uint64_t(-v) > counts[part])
                failAt(path, l.number(), column,
                       cat(names[part], " index ", v, " reaches before the first ", names[part], " (",
                           counts[part], " so far)"));
            } else if (std::uint64_t(v) > largest[part].index) {
              largest[part] = {std::uint64_t(v), l.number(), column};
            }
          }
          if (slash == std::string_view::npos) break;
          rest = rest.substr(slash + 1);
          column += slash + 1;
        }
      }
      ++faces;
    }
  }
  for (int k = 0; k < 3; ++k)
    if (largest[k].index > counts[k])
      failAt(path, largest[k].line, largest[k].column,
             cat(names[k], " index ", largest[k].index, " is out of range (the file has ", counts[k], " ",
                 counts[k] == 1 ? names[k] : plurals[k], ")"));
  if (faces == 0) throwInput(path, ": no faces (an OBJ mesh needs 'f' lines; is this an OBJ file?)");
  MeshExpectation e;
  e.faces = faces;
  e.vertices = counts[0];
  return e;
}

// ---- STL --------------------------------------------------------------------

MeshExpectation checkStl(const std::string& bytes, const std::string& path) {
  if (bytes.empty()) throwInput(path, ": empty file");
  const std::size_t first = bytes.find_first_not_of(" \t\r\n");
  const bool solid = first != std::string::npos && bytes.compare(first, 5, "solid") == 0;
  MeshExpectation e;
  if (bytes.size() >= 84) {
    const std::uint64_t triangles = u32le(bytes, 80);
    if (addSat(84, mulSat(triangles, 50)) == bytes.size()) {
      if (triangles == 0) throwInput(path, ": a binary STL of 0 triangles");
      for (std::uint64_t i = 0; i < triangles; ++i)
        for (int k = 3; k < 12; ++k) {  // the three vertices (the facet normal is not read)
          float v;
          std::memcpy(&v, bytes.data() + 84 + i * 50 + std::uint64_t(k) * 4, 4);
          if (!std::isfinite(v))
            throwInput(path, ": triangle ", i, " has a coordinate that is not a finite number (", v, ")");
        }
      e.faces = triangles;
      e.binary = true;
      return e;
    }
    if (!solid)
      throwInput(path, ": a binary STL of ", triangles, " triangles (the count at byte 80) is 84 + 50 × ",
                 triangles, " = ", addSat(84, mulSat(triangles, 50)), " bytes, but the file has ",
                 bytes.size(), " (truncated, or not an STL)");
  } else if (!solid) {
    throwInput(path, ": ", bytes.size(),
               " bytes is too short for a binary STL (84 at least) and it is no ASCII STL ('solid …')");
  }
  Lines l(bytes);
  int lastLine = 0;
  std::string_view lastKey;
  while (l.next()) {
    const auto& t = l.tokens();
    if (t.empty()) continue;
    lastLine = l.number();
    lastKey = t[0].text;
    if (t[0].text == "vertex") numbers(path, l.number(), t, 1, 3, "a vertex");
    if (t[0].text == "facet") ++e.faces;
  }
  if (lastKey != "endsolid")
    failAt(path, lastLine, 0, "an ASCII STL ends with 'endsolid' (the file is truncated, or not an STL)");
  if (e.faces == 0) throwInput(path, ": no facets (an ASCII STL holds 'facet … endfacet' blocks)");
  return e;
}

// ---- OFF --------------------------------------------------------------------

MeshExpectation checkOff(const std::string& text, const std::string& path) {
  if (text.empty()) throwInput(path, ": empty file");
  Lines l(text);
  // Lines with tokens (comments and blank lines skipped).
  std::vector<Token> t;
  auto nextLine = [&]() {
    while (l.next()) {
      t = l.tokens();
      if (!t.empty()) return true;
    }
    return false;
  };
  if (!nextLine()) throwInput(path, ": no OFF header");
  const std::string_view key = t[0].text;
  std::string_view core = key;
  if (core.substr(0, 2) == "ST") core.remove_prefix(2);
  if (!core.empty() && core[0] == 'C') core.remove_prefix(1);
  if (!core.empty() && core[0] == 'N') core.remove_prefix(1);
  if (core != "OFF") {
    if (key.find("OFF") != std::string_view::npos)
      failAt(path, l.number(), 0, cat("'", shown(key), "' files are not supported (OFF, COFF, NOFF, STOFF)"));
    failAt(path, l.number(), 0, cat("expected 'OFF', got '", shown(key), "'"));
  }
  std::size_t at = 1;
  if (t.size() > 1 && t[1].text == "BINARY")
    failAt(path, l.number(), t[1].column, "binary OFF is not supported (write it as ASCII OFF, PLY or GLB)");
  if (t.size() == 1) {
    if (!nextLine()) throwInput(path, ": the file ends after 'OFF' (expected the vertex and face counts)");
    at = 0;
  }
  long long counts[2] = {0, 0};
  for (int k = 0; k < 2; ++k)
    if (at + std::size_t(k) >= t.size() || !integer(t[at + std::size_t(k)].text, &counts[k]) || counts[k] < 0)
      failAt(path, l.number(), at + std::size_t(k) < t.size() ? t[at + std::size_t(k)].column : 0,
             "expected the counts 'vertices faces [edges]'");
  const std::uint64_t nv = std::uint64_t(counts[0]), nf = std::uint64_t(counts[1]);
  const std::uint64_t rest = text.size() - std::min<std::size_t>(l.end(), text.size());
  // "0 0 0" and "3 0 1 2" are the shortest lines.
  if (addSat(mulSat(nv, 6), mulSat(nf, 8)) > addSat(rest, 2))
    failAt(path, l.number(), t[at].column,
           cat("the header declares ", nv, " vertices and ", nf, " faces, more than the ", rest,
               " bytes after it can hold (truncated?)"));
  if (nf == 0) throwInput(path, ": no faces (the header declares 0)");
  const int countsLine = l.number();
  for (std::uint64_t i = 0; i < nv; ++i) {
    if (!nextLine())
      failAt(path, countsLine, 0, cat("the file ends after ", i, " of the ", nv, " vertices it declares"));
    numbers(path, l.number(), t, 0, 3, "a vertex");
  }
  std::vector<long long> ring;
  for (std::uint64_t i = 0; i < nf; ++i) {
    if (!nextLine())
      failAt(path, countsLine, 0, cat("the file ends after ", i, " of the ", nf, " faces it declares"));
    long long n = 0;
    if (!integer(t[0].text, &n) || n < 3)
      failAt(path, l.number(), t[0].column,
             cat("a face starts with its vertex count (3 or more), got '", shown(t[0].text), "'"));
    if (t.size() < std::size_t(n) + 1)
      failAt(path, l.number(), t.back().column,
             cat("a face of ", n, " vertices needs ", n, " indices, got ", t.size() - 1));
    ring.clear();
    for (std::size_t k = 1; k <= std::size_t(n); ++k) {
      long long v = 0;
      if (!integer(t[k].text, &v) || v < 0 || std::uint64_t(v) >= nv)
        failAt(path, l.number(), t[k].column,
               cat("vertex index '", shown(t[k].text), "' is out of range (0 … ", nv == 0 ? 0 : nv - 1, ")"));
      ring.push_back(v);
    }
    std::sort(ring.begin(), ring.end());
    if (std::adjacent_find(ring.begin(), ring.end()) != ring.end())
      failAt(path, l.number(), t[0].column, "a face names the same vertex twice");
  }
  MeshExpectation e;
  e.faces = nf;
  e.vertices = nv;
  e.exactFaces = true;
  return e;
}

// ---- PLY --------------------------------------------------------------------

MeshExpectation checkPly(const std::string& bytes, const std::string& path) {
  if (bytes.empty()) throwInput(path, ": empty file");
  auto typeSize = [](std::string_view t) -> int {
    if (t == "char" || t == "uchar" || t == "int8" || t == "uint8") return 1;
    if (t == "short" || t == "ushort" || t == "int16" || t == "uint16") return 2;
    if (t == "int" || t == "uint" || t == "int32" || t == "uint32" || t == "float" || t == "float32")
      return 4;
    if (t == "double" || t == "float64") return 8;
    return 0;
  };
  struct Element {
    std::string name;
    std::uint64_t count = 0;
    std::uint64_t minBinary = 0;  // bytes per element at least
    std::uint64_t minTokens = 0;  // ASCII values per element at least
  };
  std::vector<Element> elements;
  bool ascii = false, sawFormat = false, ended = false;
  Lines l(bytes);
  std::size_t body = 0;
  while (l.next()) {
    const auto& t = l.tokens();
    if (l.number() == 1) {
      if (t.empty() || t[0].text != "ply") failAt(path, 1, 0, "expected 'ply' (not a PLY file)");
      continue;
    }
    if (t.empty() || t[0].text == "comment" || t[0].text == "obj_info") continue;
    const std::string_view key = t[0].text;
    if (key == "end_header") {
      ended = true;
      body = l.end();
      break;
    }
    if (key == "format") {
      // Exactly so: OpenMesh reads the version as a number and, when that
      // fails, loops for ever looking for end_header (found by fuzz_mesh).
      if (t.size() != 3 ||
          (t[1].text != "ascii" && t[1].text != "binary_little_endian" && t[1].text != "binary_big_endian") ||
          t[2].text != "1.0")
        failAt(path, l.number(), 0, "expected 'format ascii|binary_little_endian|binary_big_endian 1.0'");
      ascii = t[1].text == "ascii";
      sawFormat = true;
    } else if (key == "element") {
      long long n = 0;
      if (t.size() != 3 || !integer(t[2].text, &n) || n < 0)
        failAt(path, l.number(), 0, "expected 'element NAME COUNT'");
      if (n > 0x7fffffff)  // OpenMesh reads counts as 32-bit: a larger one fails its stream (see format)
        failAt(path, l.number(), t[2].column, cat("an element count of ", n, " (at most 2^31 - 1)"));
      elements.push_back({std::string(t[1].text), std::uint64_t(n), 0, 0});
    } else if (key == "property") {
      if (elements.empty()) failAt(path, l.number(), 0, "a property before any element");
      Element& e = elements.back();
      if (t.size() >= 5 && t[1].text == "list") {
        const int count = typeSize(t[2].text), item = typeSize(t[3].text);
        if (count == 0 || item == 0) failAt(path, l.number(), t[2].column, "unknown property type");
        const bool indices = t[4].text == "vertex_indices" || t[4].text == "vertex_index";
        e.minBinary += std::uint64_t(count) + (indices ? 3u * std::uint64_t(item) : 0u);
        e.minTokens += indices ? 4 : 1;
      } else {
        const int size = t.size() >= 3 ? typeSize(t[1].text) : 0;
        if (size == 0) failAt(path, l.number(), t.size() > 1 ? t[1].column : 0, "unknown property type");
        e.minBinary += std::uint64_t(size);
        e.minTokens += 1;
      }
    } else {
      failAt(path, l.number(), 0, cat("unexpected '", shown(key), "' in the PLY header"));
    }
  }
  if (!ended) throwInput(path, ": the PLY header has no 'end_header' (truncated, or not a PLY file)");
  if (!sawFormat) throwInput(path, ": the PLY header has no 'format' line");
  MeshExpectation out;
  out.exactFaces = true;
  std::uint64_t need = 0;
  for (const Element& e : elements) {
    if (e.name == "vertex") out.vertices = e.count;
    if (e.name == "face") out.faces = e.count;
    need = addSat(need, mulSat(e.count, ascii ? e.minTokens * 2 : e.minBinary));
  }
  const std::uint64_t have = bytes.size() - body;
  if (need > addSat(have, 1))
    throwInput(path, ": the header declares ", out.vertices, " vertices and ", out.faces,
               " faces, more than the ", have, " bytes after it can hold (truncated?)");
  if (out.faces == 0) throwInput(path, ": no faces (the header declares none)");
  if (ascii) {
    // Every value of an ASCII body is a finite number: OpenMesh reads a
    // 'nan' or a word as 0 and goes on.
    std::uint64_t values = 0;
    Lines b(std::string_view(bytes).substr(body));
    const int headerLines = l.number();
    while (b.next())
      for (const Token& t : b.tokens()) {
        if (!finiteNumber(t.text))
          failAt(path, headerLines + b.number(), t.column,
                 cat("'", shown(t.text), "' is not a finite number"));
        ++values;
      }
    std::uint64_t least = 0;
    for (const Element& e : elements) least = addSat(least, mulSat(e.count, e.minTokens));
    if (values < least)
      throwInput(path, ": the body has ", values, " values, fewer than the ", least,
                 " its header declares (truncated?)");
  }
  return out;
}

}  // namespace proc::io::detail
