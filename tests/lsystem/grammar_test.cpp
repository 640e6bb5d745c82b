#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "../test_util.hpp"
#include "proc/core/error.hpp"
#include "proc/lsystem/derivation.hpp"

namespace proc::lsystem {
namespace {

using test::run;

// The corpus of malformed grammars: each file's first line names the
// expected location and message.
TEST(LsystemErrors, MalformedGrammarCorpus) {
  int files = 0;
  for (const auto& entry :
       std::filesystem::directory_iterator(std::string(PROC_TEST_DATA) + "/lsystem/bad")) {
    const std::string path = entry.path().string();
    std::ifstream in(path);
    std::string first;
    std::getline(in, first);
    ASSERT_EQ(first.rfind("# expect: ", 0), 0u) << path;
    const std::string expect = first.substr(10);  // "LINE:COL: message"
    const std::size_t split = expect.find(": ");
    const std::string where = expect.substr(0, split), message = expect.substr(split + 2);
    try {
      const Grammar g = loadGrammar(path);
      run(g, 1);
      ADD_FAILURE() << path << ": no error";
    } catch (const Error& e) {
      const std::string what = e.what();
      EXPECT_EQ(what.rfind(path + ":" + where + ": ", 0), 0u) << path << "\n  got: " << what;
      EXPECT_NE(what.find(message), std::string::npos) << path << "\n  got: " << what;
    }
    ++files;
  }
  EXPECT_GE(files, 30);
}

std::string grammarError(std::string_view text) {
  try {
    parseGrammar(text, "g.lsys");
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kInput);
    return e.what();
  }
  return "no error";
}

TEST(LsystemErrors, NulBytesAreNotModules) {
  // Before: the NUL became a module symbol of its own.
  EXPECT_EQ(grammarError(std::string("axiom: F") + '\0' + "G\n"),
            "g.lsys:1:9: a NUL byte (0x00): not a text file");
  EXPECT_EQ(grammarError("axiom: F\nF -> F\x02"
                         "F\n"),
            "g.lsys:2:7: control character 0x02 (not text)");
}

TEST(LsystemErrors, OverflowingDefineNamesItsOperator) {
  // Before: ": expression gives inf", with no file at all.
  EXPECT_EQ(grammarError("axiom: F\ndefine: a = 1e300\ndefine: b = a*a\n"),
            "g.lsys:3:14: expression gives inf");
  EXPECT_EQ(grammarError("axiom: F(2^2000)\n"), "g.lsys:1:11: expression gives inf");
}

TEST(LsystemErrors, MissingGrammarIsAnInputError) {
  test::TempDir dir;
  try {
    loadGrammar(dir / "none.lsys");
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.exitCode(), 2);  // was kIo (exit 1)
    EXPECT_EQ(std::string(e.what()), dir / "none.lsys" + ": file not found");
  }
}

}  // namespace
}  // namespace proc::lsystem
