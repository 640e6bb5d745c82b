// Non-ASCII text: toml++ sees only ASCII, the scene sees the original text,
// messages count columns in characters of the file.
#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

#include "fixtures.hpp"
#include "proc/scene/scene.hpp"

namespace proc::scene {
namespace {

using test::errorOf;

TEST(Scene, NonAsciiTextInStringsAndCommentsButNowhereElse) {
  // UTF-8 in strings survives (toml++ sees it as \u escapes) …
  const SceneDesc s = parseScene(
      "# café\n[material.\"café\"]\n[object.s]\ntype = \"sphere\"\nmaterial = \"café\"\n", "s.toml");
  ASSERT_EQ(s.materials.size(), 1u);
  EXPECT_EQ(s.materials[0].name, "café");
  EXPECT_EQ(s.objects[0].material, "café");
  // … and columns after it are still counted in characters of the file.
  EXPECT_EQ(errorOf("[object.s]\ntype = \"sphère\" x\n"), errorOf("[object.s]\ntype = \"sphere\" x\n"));
  EXPECT_EQ(
      errorOf("[object.sé]\n"),
      "s.toml:1:10: unexpected non-ASCII character (allowed only in strings and comments; quote the key)");
  EXPECT_EQ(errorOf("[object.s]\ntype = \"s\xff\"\n"), "s.toml:2:10: invalid UTF-8");
}

// "\U0001F332" (4 bytes, beyond the BMP), "\u20AC" (3 bytes), "\u00E9" (2 bytes).
const std::string kTree = "\xF0\x9F\x8C\xB2", kEuro = "\xE2\x82\xAC", kE = "\xC3\xA9";

TEST(TomlAscii, StringsOfEveryUtf8LengthComeBackAsTheOriginalBytes) {
  // Basic and multi-line basic strings, in keys and values, with an escaped
  // quote before the non-ASCII character.
  const std::string text = "[material.\"" + kTree + kEuro + "\"]\n" +  //
                           "[material.\"a\\\"" + kE + "\"]  # " + kE + kTree + "\n" +
                           "[object.s]\ntype = \"sphere\"\nmaterial = \"" + kTree + kEuro + "\"\n" +
                           "[object.t]\ntype = \"sphere\"\nmaterial = \"\"\"a\\\"" + kE + "\"\"\"\n";
  const SceneDesc s = parseScene(text, "s.toml");
  std::vector<std::string> names;
  for (const auto& m : s.materials) names.push_back(m.name);
  EXPECT_NE(std::find(names.begin(), names.end(), kTree + kEuro), names.end());
  EXPECT_NE(std::find(names.begin(), names.end(), "a\"" + kE), names.end());
  ASSERT_EQ(s.objects.size(), 2u);
  EXPECT_EQ(s.objects[0].material, kTree + kEuro);
  EXPECT_EQ(s.objects[1].material, "a\"" + kE);
}

TEST(TomlAscii, ColumnsAfterNonAsciiCountCharactersOfTheFile) {
  // 'b' at column 17: `objects = [` is 11 characters, the tree one. toml++
  // sees "\U0001F332" there (10), so an unmapped column would be 26.
  const std::string objects =
      errorOf("objects = [\"" + kTree + "\", \"b\"]\n[object.\"" + kTree + "\"]\ntype = \"sphere\"\n");
  EXPECT_EQ(objects.rfind("s.toml:1:17: 'objects' names 'b'", 0), 0u) << objects;
  // A syntax error of toml++'s own: the stray x is at column 14.
  const std::string syntax = errorOf("[object.s]\ntype = \"" + kE + kE + kE + "\" x\n");
  EXPECT_EQ(syntax.rfind("s.toml:2:14:", 0), 0u) << syntax;
  // Non-ASCII in a literal string is refused where it stands (column 13).
  EXPECT_EQ(
      errorOf("[object.s]\nmaterial = '" + kE + "'\n"),
      "s.toml:2:13: non-ASCII characters are not supported in 'literal' strings: use a \"basic\" string");
  // A truncated sequence is invalid UTF-8 at the column of its first byte.
  EXPECT_EQ(errorOf("[object.s]\ntype = \"" + kEuro.substr(0, 2) + "\"\n"), "s.toml:2:9: invalid UTF-8");
}

}  // namespace
}  // namespace proc::scene
