#include "toml_ascii.hpp"

#include "proc/core/error.hpp"

namespace proc::scene::detail {

AsciiText toAscii(std::string_view t, const std::string& path) {
  AsciiText out;
  out.text.reserve(t.size());
  int line = 1, col = 1;
  std::vector<int> map;  // for the current line
  bool changed = false;
  enum { kCode, kComment, kBasic, kLiteral, kMultiBasic, kMultiLiteral } state = kCode;
  auto emit = [&](std::string_view s, int origCol) {
    out.text += s;
    for (std::size_t k = 0; k < s.size(); ++k) map.push_back(origCol);
  };
  for (std::size_t i = 0; i < t.size();) {
    const unsigned char c = static_cast<unsigned char>(t[i]);
    const auto starts = [&](std::string_view s) { return t.substr(i, s.size()) == s; };
    if (c == '\n') {
      if (changed) out.columns[line] = map;
      map.clear(), changed = false;
      out.text += '\n';
      ++line, col = 1, ++i;
      if (state == kComment || state == kBasic || state == kLiteral) state = kCode;
      continue;
    }
    if (c >= 0x80) {
      // Decode one UTF-8 sequence.
      const int len = c >= 0xF0 ? 4 : c >= 0xE0 ? 3 : c >= 0xC0 ? 2 : 0;
      std::uint32_t cp = len == 4 ? c & 7u : len == 3 ? c & 15u : c & 31u;
      bool ok = len > 0 && i + std::size_t(len) <= t.size();
      for (int k = 1; ok && k < len; ++k) {
        const unsigned char d = static_cast<unsigned char>(t[i + std::size_t(k)]);
        ok = (d & 0xC0) == 0x80;
        cp = (cp << 6) | (d & 63u);
      }
      ok = ok && cp <= 0x10FFFF && !(cp >= 0xD800 && cp <= 0xDFFF) &&
           cp >= (len == 2   ? 0x80u
                  : len == 3 ? 0x800u
                             : 0x10000u);
      if (!ok) throwInput(path, ":", line, ":", col, ": invalid UTF-8");
      if (state == kBasic || state == kMultiBasic) {
        char buf[16];
        std::snprintf(buf, sizeof buf, cp > 0xFFFF ? "\\U%08X" : "\\u%04X", unsigned(cp));
        emit(buf, col);
      } else if (state == kComment) {
        emit("?", col);
      } else if (state == kCode) {
        throwInput(path, ":", line, ":", col,
                   ": unexpected non-ASCII character (allowed only in strings and comments; quote the key)");
      } else {
        throwInput(path, ":", line, ":", col,
                   ": non-ASCII characters are not supported in 'literal' strings: use a \"basic\" string");
      }
      changed = true;
      i += std::size_t(len), ++col;
      continue;
    }
    std::size_t take = 1;
    switch (state) {
      case kCode:
        if (c == '#')
          state = kComment;
        else if (starts("\"\"\""))
          state = kMultiBasic, take = 3;
        else if (starts("'''"))
          state = kMultiLiteral, take = 3;
        else if (c == '"')
          state = kBasic;
        else if (c == '\'')
          state = kLiteral;
        break;
      case kComment: break;
      case kBasic:
      case kMultiBasic:
        if (c == '\\' && i + 1 < t.size() && static_cast<unsigned char>(t[i + 1]) >= 0x80)
          throwInput(path, ":", line, ":", col, ": invalid escape sequence in a string");
        if (c == '\\' && i + 1 < t.size() && t[i + 1] != '\n')
          take = 2;
        else if (state == kBasic && c == '"')
          state = kCode;
        else if (state == kMultiBasic && starts("\"\"\""))
          state = kCode, take = 3;
        break;
      case kLiteral:
        if (c == '\'') state = kCode;
        break;
      case kMultiLiteral:
        if (starts("'''")) state = kCode, take = 3;
        break;
    }
    for (std::size_t k = 0; k < take && i < t.size() && t[i] != '\n'; ++k, ++i, ++col)
      emit(t.substr(i, 1), col);
  }
  if (changed) out.columns[line] = map;
  return out;
}

}  // namespace proc::scene::detail
