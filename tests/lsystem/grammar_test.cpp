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

}  // namespace
}  // namespace proc::lsystem
