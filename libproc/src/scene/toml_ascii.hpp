// toml++ 3.3 reaches __builtin_unreachable on some non-ASCII code points
// (found by fuzz_scene), so toml++ only ever sees ASCII: non-ASCII characters
// in basic strings become \u escapes, in comments '?'; elsewhere (TOML allows
// them nowhere else) and in literal strings they are refused with their
// position. `columns` maps each changed line's columns back to the original.
// Internal to the scene module.
#pragma once
#include <map>
#include <string>
#include <string_view>
#include <vector>

namespace proc::scene::detail {

struct AsciiText {
  std::string text;
  std::map<int, std::vector<int>> columns;  // line → original column of each new column
};

/// The ASCII text toml++ may see, or throws Error(kInput) "path:line:col: …"
/// for invalid UTF-8, non-ASCII outside basic strings and comments, or a bad
/// escape. Linear in the text's length.
AsciiText toAscii(std::string_view text, const std::string& path);

}  // namespace proc::scene::detail
