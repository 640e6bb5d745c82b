// Non-ASCII text: toml++ sees only ASCII, the scene sees the original text,
// messages count columns in characters of the file.
#include <gtest/gtest.h>

#include <string>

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

}  // namespace
}  // namespace proc::scene
