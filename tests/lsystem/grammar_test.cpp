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

// Past 16 MiB a grammar is refused before parsing (parsing costs ~150 bytes
// and ~2 µs per module), at 16 MiB it parses.
TEST(LsystemErrors, GrammarFileSizeIsLimited) {
  const std::string head = "axiom: F\niterations: 1\nF -> ";
  std::string text = head + std::string((std::size_t{16} << 20) - head.size(), 'F');
  EXPECT_NO_THROW(parseGrammar(text, "big.lsys"));
  text += 'F';
  try {
    parseGrammar(text, "big.lsys");
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kInput);
    EXPECT_EQ(
        std::string(e.what()).rfind("big.lsys: grammar file of 16.0 MiB is larger than the 16.0 MiB", 0), 0u)
        << e.what();
  }
}

// Many declared names: the longest declared name wins at each position, as
// the manual says, however many there are.
TEST(LsystemErrors, LongestDeclaredNameWins) {
  std::string names;
  for (int i = 0; i < 5000; ++i) names.append(1, 'N').append(std::to_string(i)).append(1, ' ');
  const Grammar g = parseGrammar("module: " + names + "\naxiom: N12N1N123\niterations: 0\n", "g.lsys");
  ASSERT_EQ(g.axiom.size(), 3u);
  EXPECT_EQ(g.name(g.axiom[0].symbol), "N12");
  EXPECT_EQ(g.name(g.axiom[1].symbol), "N1");
  EXPECT_EQ(g.name(g.axiom[2].symbol), "N123");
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
