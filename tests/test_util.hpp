// Helpers shared by the test suites: temporary folders, running the CLI.
#pragma once

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "proc/lsystem/derivation.hpp"
#include "proc/lsystem/turtle.hpp"
#include "proc/mesh/tri_mesh.hpp"

namespace proc::test {

/// grammars/<name>.lsys of the source tree.
inline std::string grammarPath(const std::string& name) {
  return std::string(PROC_GRAMMARS) + "/" + name + ".lsys";
}

/// Derives `g` for n steps (its own iterations by default) with `seed`.
inline lsystem::Derivation run(const lsystem::Grammar& g, std::optional<int> n = std::nullopt,
                               std::optional<std::uint64_t> seed = std::nullopt) {
  lsystem::DeriveOptions o;
  o.iterations = n;
  o.seed = seed;
  return lsystem::derive(g, o);
}

/// Derives, applies the interpretation rules and runs the turtle.
inline lsystem::TurtleResult draw(const lsystem::Grammar& g, std::optional<int> n = std::nullopt) {
  lsystem::DeriveOptions o;
  o.iterations = n;
  const lsystem::Derivation d = lsystem::derive(g, o);
  const lsystem::ModuleString drawn = lsystem::interpret(g, d.string, g.seed, nullptr, 2000000000);
  return lsystem::interpretTurtle(g, drawn, lsystem::TurtleSettings::from(g));
}

inline lsystem::TurtleResult drawText(const std::string& text, std::optional<int> n = std::nullopt) {
  return draw(lsystem::parseGrammar(text, "test.lsys"), n);
}

/// A fresh folder under the system temp dir, removed at destruction.
class TempDir {
 public:
  TempDir() {
    std::string pattern = (std::filesystem::temp_directory_path() / "proc-test-XXXXXX").string();
    path_ = ::mkdtemp(pattern.data());
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  std::string operator/(const std::string& name) const { return (path_ / name).string(); }
  const std::filesystem::path& path() const { return path_; }
  /// Names of all entries (hidden ones included), sorted.
  std::string listing() const {
    std::string out;
    std::vector<std::string> names;
    for (const auto& e : std::filesystem::directory_iterator(path_))
      names.push_back(e.path().filename().string());
    std::sort(names.begin(), names.end());
    for (const auto& n : names) out += n + " ";
    return out;
  }

 private:
  std::filesystem::path path_;
};

struct RunResult {
  int exitCode = -1;
  std::string out;  ///< stdout
  std::string err;  ///< stderr
};

inline std::string readText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

/// Runs `proc <args>` through the shell, capturing stdout and stderr.
inline RunResult runProc(const std::string& args, const std::string& env = "") {
  TempDir capture;
  const std::string cmd =
      env + " " + PROC_CLI_PATH + " " + args + " >" + (capture / "out") + " 2>" + (capture / "err");
  const int status = std::system(cmd.c_str());
  RunResult r;
  r.exitCode = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  r.out = readText(capture / "out");
  r.err = readText(capture / "err");
  return r;
}

/// Rows of tests/data/lsystem-counts.md: figure id ("1.24a"), grammar file
/// stem ("abop-1.24a"), and the row's cells (0 = figure … 8 = bounding box).
struct CountsRow {
  std::string figure, grammar;
  std::vector<std::string> cells;
};
inline std::vector<CountsRow> lsystemCountsTable() {
  const std::map<std::string, std::string> files = {
      {"1.24a", "abop-1.24a"}, {"1.24b", "abop-1.24b"}, {"1.24c", "abop-1.24c"}, {"1.24d", "abop-1.24d"},
      {"1.24e", "abop-1.24e"}, {"1.6", "abop-1.6"},     {"1.7b", "abop-1.7b"},   {"1.9a", "abop-1.9a"},
      {"1.9b", "abop-1.9b"},   {"1.10a", "abop-1.10a"}, {"3D", "hilbert3d"},     {"2.6a", "abop-2.6a"},
      {"1.31a", "abop-1.31a"}};
  std::ifstream in(std::string(PROC_TEST_DATA) + "/lsystem-counts.md");
  std::vector<CountsRow> rows;
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("| ", 0) != 0 || line.find("---") != std::string::npos || line.find("| figure") == 0)
      continue;
    CountsRow row;
    std::stringstream ss(line.substr(1));
    for (std::string cell; std::getline(ss, cell, '|');) row.cells.push_back(cell);
    row.figure = row.cells[0].substr(1, row.cells[0].find(' ', 1) - 1);
    const auto f = files.find(row.figure);
    row.grammar = f == files.end() ? "" : f->second;
    rows.push_back(std::move(row));
  }
  return rows;
}

/// Edge counts of a triangle mesh: boundary (1 triangle), shared (2),
/// over-shared (3 or more).
struct EdgeCounts {
  std::size_t boundary = 0, shared = 0, overShared = 0;
};

// Edges of a mesh after welding vertices at identical positions.
inline EdgeCounts edgesOf(const mesh::TriMesh& m) {
  std::map<std::array<float, 3>, std::uint32_t> weld;
  std::vector<std::uint32_t> id(m.vertexCount());
  for (std::size_t i = 0; i < m.vertexCount(); ++i)
    id[i] = weld.emplace(std::array<float, 3>{m.positions[i].x, m.positions[i].y, m.positions[i].z},
                         std::uint32_t(weld.size()))
                .first->second;
  std::map<std::pair<std::uint32_t, std::uint32_t>, int> edges;
  for (std::size_t t = 0; t < m.triangleCount(); ++t)
    for (int k = 0; k < 3; ++k) {
      std::uint32_t a = id[m.indices[3 * t + std::size_t(k)]],
                    b = id[m.indices[3 * t + std::size_t(k + 1) % 3]];
      ++edges[{std::min(a, b), std::max(a, b)}];
    }
  EdgeCounts c;
  for (const auto& [e, n] : edges) (n == 1 ? c.boundary : n == 2 ? c.shared : c.overShared) += 1;
  return c;
}

}  // namespace proc::test
