// Shared pieces of the `proc` verbs: the options every verb has, parsers for
// sizes, seeds and lists, output planning (format by extension, writability,
// duplicates), the progress display and the --json report.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "proc/core/error.hpp"
#include "proc/core/progress.hpp"
#include "proc/core/stats.hpp"
#include "proc/io/image.hpp"
#include "proc/io/mesh_io.hpp"
#include "proc/io/output_set.hpp"

namespace proc::cli {

/// Options shared by every verb (STYLE.md's CLI contract).
struct CommonOptions {
  int threads = 0;
  bool quiet = false;
  bool json = false;
  std::string jsonFile;  ///< empty: stdout
  std::string memoryLimit;
  std::string simd = "auto";
  CLI::Option* jsonOption = nullptr;
  // Output options (addOutputOptions), of the verbs that write files.
  std::string compression;           ///< EXR/TIFF compression; empty: zip
  std::vector<std::string> attribs;  ///< NAME=VALUE metadata for every image and GLB
};

/// Adds --threads, --quiet, --json[=FILE], --memory-limit, --simd to a verb.
void addCommonOptions(CLI::App& app, CommonOptions& options);

/// --compression and --attrib NAME=VALUE (repeatable), for the verbs that
/// write images or meshes; checked by applyCommonOptions and checkOutputs,
/// carried into every output by baseMetadata.
void addOutputOptions(CLI::App& app, CommonOptions& options);

/// The one line an error is reported as: "file:line:col: error: …" when the
/// message starts at a place in a file, else "VERB: error: …" (VERB as
/// "proc lsystem check").
std::string errorLine(const std::string& verb, const Error& e);

/// The command line of this run (set once by main), shell-quoted: the
/// provenance every output carries as proc:command_line.
void setCommandLine(int argc, char** argv);
const std::string& commandLine();

/// Values shell completion offers for a positional that CLI11 does not
/// check against a set (fractal kinds); options with IsMember need none.
void setCompletionValues(const CLI::Option* option, std::vector<std::string> values);
const std::vector<std::string>* completionValues(const CLI::Option* option);

/// --precision N of the verbs that write meshes: digits after the decimal
/// point in text mesh formats (OBJ, OFF, MTL), 0 … 17 (else a usage error);
/// -1, the default, is the shortest form that reads back exactly.
void addMeshPrecisionOption(CLI::App& app, int& precision, const std::string& group = "");

/// The stats of a mesh write: write.bytes, write.mb_per_s and, with a
/// precision, write.rounding (world units).
void reportMeshWrite(Stats& stats, const io::MeshWriteResult& written, int precision);

/// Resolves --json and applies the memory limit and SIMD choice.
void applyCommonOptions(CommonOptions& options);

/// "1025" → (1025, 1025), "1920x1080" → (1920, 1080). Throws Error(kUsage).
std::pair<std::int64_t, std::int64_t> parseSize(const std::string& text, const char* flag,
                                                std::int64_t minimum, std::int64_t maximum);
/// Decimal (or 0x hex) unsigned 64-bit. Throws Error(kUsage).
std::uint64_t parseSeed(const std::string& text);
/// Comma-separated list of exactly `count` finite numbers.
std::vector<double> parseNumbers(const std::string& text, const char* flag, std::size_t count);
/// Comma-separated list of exactly `count` 64-bit integers.
std::vector<std::int64_t> parseIntegers(const std::string& text, const char* flag, std::size_t count);

/// A file the verb will write.
struct OutputPlan {
  std::string kind;  ///< "height", "normal", "mesh", …; "json", "scene", "sidecar" and "materials" are not
                     ///< checked for an extension
  std::string path;
};

/// Checks every output before any work: known extension for its kind (images
/// or meshes), not a directory, folder writable, and no two files the same —
/// compared by identity (device and inode of an existing file, else the
/// canonical folder + name), not as strings, so `./h.png` is `h.png`. The
/// files a write adds (a RAW's .json sidecar, an OBJ's .mtl) and --json=FILE
/// (from `common`) are outputs too; no output may be one of `inputs` (the
/// grammar, the scene and what it refers to, the previewed file). Throws
/// Error(kUsage) (exit 2) with one line naming both files.
void checkOutputs(std::vector<OutputPlan> outputs, const std::vector<std::string>& inputs = {},
                  const CommonOptions* common = nullptr);

/// Flushes stdout and throws Error(kIo) "stdout: cannot write: …" if any
/// write to it failed (a full disk, /dev/full, a closed pipe).
void checkStdout();

/// Every numeric option given on the command line, of `app` and its parsed
/// subcommands, read again strictly: not empty, the whole text a number,
/// floating values finite, integer options non-negative and within 64 bits.
/// CLI11 alone lets "" through as 0 and a huge or negative count wrap into
/// "no limit". Throws Error(kUsage) naming the option.
void checkNumericOptions(const CLI::App& app);

/// The report a verb builds as it runs: printed as text on stderr (unless
/// quiet) and as one JSON object with --json.
class Report {
 public:
  Report(std::string command, const CommonOptions& options);
  nlohmann::ordered_json& parameters() { return parameters_; }
  /// Verb-specific results for --json (e.g. modules per step).
  nlohmann::ordered_json& results() { return results_; }
  void addOutput(const std::string& kind, const std::string& path, const std::string& detail,
                 std::int64_t width = 0, std::int64_t height = 0);
  void note(const std::string& message);  ///< to stderr now, unless quiet
  /// A result that may be wrong or is not what was asked: "proc VERB:
  /// warning: …" on stderr (even with --quiet) and in the JSON's "warnings".
  void warn(const std::string& message);
  Stats& stats() { return stats_; }
  /// The run's outputs: every writer writes into this set, committed by finish().
  io::OutputSet* outputs() { return &outputs_; }
  /// Emits the JSON (to its file, in the set, or to stdout, checked), then
  /// commits every output together, then prints the summary on stderr.
  void finish(double seconds);

 private:
  std::string command_;
  const CommonOptions& options_;
  nlohmann::ordered_json parameters_ = nlohmann::ordered_json::object();
  nlohmann::ordered_json outputList_ = nlohmann::ordered_json::array();
  nlohmann::ordered_json results_ = nlohmann::ordered_json::object();
  std::vector<std::string> lines_;
  std::vector<std::string> warnings_;
  Stats stats_;
  io::OutputSet outputs_;
};

/// A progress sink for stderr: a redrawn bar on a terminal, coarse
/// "progress: stage 40%" lines otherwise (only for stages longer than 1 s),
/// nothing with --quiet (returns null).
std::unique_ptr<ProgressSink> makeProgressSink(const CommonOptions& options);

/// Metadata every output carries: proc:version, proc:command (the verb),
/// proc:command_line, the --attrib pairs, and the --compression choice (as
/// the key "compression", which the image writer takes as its setting).
io::Metadata baseMetadata(const std::string& command);

}  // namespace proc::cli
