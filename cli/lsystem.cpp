// proc lsystem: derive an L-system grammar (and, with the turtle, draw it);
// `proc lsystem check` lints a grammar.
#include <iostream>

#include "common.hpp"
#include "proc/core/error.hpp"
#include "proc/core/parallel.hpp"
#include "proc/lsystem/derivation.hpp"
#include "proc/lsystem/lint.hpp"
#include "verbs.hpp"

namespace proc::cli {

namespace {

struct LsystemOptions {
  std::string file;
  std::optional<int> iterations;
  std::optional<std::string> seed;
  std::string emit = "none";
  int trace = 0;
  std::uint64_t maxModules = 2000000000;
  CommonOptions common;
};

struct CheckOptions {
  std::string file;
  bool strict = false;
};

const char* kFooter = R"FOOTER(Grammar files: docs/FORMATS.md (axiom:, iterations:, angle:, define:, module:,
ignore:, rules "lc < pred > rc : condition -> successor", stochastic "->(0.33)",
interpret: and decomposition: sections). Errors are file:line:col: message.

Examples:
  proc lsystem grammars/abop-1.24a.lsys --emit string
  proc lsystem grammars/abop-1.24a.lsys -n 8 --json
  proc lsystem grammars/abop-2.6a.lsys --trace 2
  proc lsystem check grammars/abop-1.31a.lsys)FOOTER";

int runDerive(LsystemOptions& o) {
  Timer total;
  applyCommonOptions(o.common);
  if (o.emit != "none" && o.common.json && o.common.jsonFile.empty())
    throw Error(ErrorKind::kUsage, "--emit writes the string to stdout: give the statistics a file with --json=FILE");
  Report report("lsystem", o.common);
  const lsystem::Grammar g = lsystem::loadGrammar(o.file);
  lsystem::DeriveOptions d;
  d.iterations = o.iterations;
  if (o.seed) d.seed = parseSeed(*o.seed);
  d.maxModules = o.maxModules;
  d.traceSteps = o.trace;
  if (o.trace > 0)
    d.trace = [&](int step, const lsystem::ModuleString& s) {
      std::cerr << "step " << step << " (" << s.size() << " modules): ";
      lsystem::writeString(std::cerr, g, s);
      std::cerr << "\n";
    };
  auto progress = makeProgressSink(o.common);
  lsystem::Derivation result;
  withThreads(o.common.threads, [&] { result = lsystem::derive(g, d, &report.stats(), progress.get()); });
  for (const std::string& w : result.warnings) std::cerr << w << "\n";
  const int iterations = o.iterations.value_or(g.iterations);
  auto& p = report.parameters();
  p["grammar"] = o.file;
  p["iterations"] = iterations;
  p["seed"] = std::to_string(d.seed.value_or(g.seed));
  p["max_modules"] = o.maxModules;
  report.results()["modules_per_step"] = result.modulesPerStep;
  const double seconds = report.stats().time("derive");
  if (seconds > 0) report.stats().setMetric("modules_per_second", double(result.string.size()) / seconds, "1/s");
  if (o.emit == "string") {
    lsystem::writeString(std::cout, g, result.string);
    std::cout << "\n" << std::flush;
  } else if (o.emit == "interpreted") {
    std::vector<std::string> warnings;
    const lsystem::ModuleString drawn =
        lsystem::interpret(g, result.string, d.seed.value_or(g.seed), &warnings, o.maxModules);
    for (const std::string& w : warnings) std::cerr << w << "\n";
    lsystem::writeString(std::cout, g, drawn);
    std::cout << "\n" << std::flush;
  }
  report.finish(total.seconds());
  return 0;
}

int runCheck(const CheckOptions& o) {
  const lsystem::Grammar g = lsystem::loadGrammar(o.file);
  const auto warnings = lsystem::lint(g);
  for (const std::string& w : warnings) std::cout << w << "\n";
  if (warnings.empty()) std::cerr << o.file << ": no problems found\n";
  return o.strict && !warnings.empty() ? 1 : 0;
}

}  // namespace

Verb registerLsystem(CLI::App& app) {
  auto options = std::make_shared<LsystemOptions>();
  auto checkOptions = std::make_shared<CheckOptions>();
  CLI::App* cmd = app.add_subcommand("lsystem", "L-system grammars: derive, emit, lint");
  LsystemOptions& o = *options;
  cmd->add_option("file", o.file, "Grammar file (.lsys)")->required();
  cmd->add_option("-n,--iterations", o.iterations, "Derivation steps (overrides 'iterations:')");
  cmd->add_option("--seed", o.seed, "Seed for stochastic rules and rand()/nrand() (overrides 'seed:')");
  cmd->add_option("--emit", o.emit, "Write the derived string to stdout: string, interpreted (after interpret: rules), none")
      ->capture_default_str()
      ->check(CLI::IsMember({"string", "interpreted", "none"}));
  cmd->add_option("--trace", o.trace, "Print the axiom and the first N steps on stderr")->capture_default_str();
  cmd->add_option("--max-modules", o.maxModules, "Refuse a step that would produce more modules (checked before allocating)")
      ->capture_default_str();
  addCommonOptions(*cmd, o.common);
  cmd->footer(kFooter);
  // `proc lsystem check FILE` (a subcommand, so `check` is not read as a file name).
  CLI::App* check = cmd->add_subcommand("check", "Lint a grammar: rules that never apply, weights, contexts, unused symbols");
  check->add_option("file", checkOptions->file, "Grammar file")->required();
  check->add_flag("--strict", checkOptions->strict, "Exit 1 when there are warnings");
  cmd->require_subcommand(0, 1);
  // The positional FILE of `lsystem` is required only without `check`.
  cmd->get_option("file")->required(false);
  return {cmd, [options, checkOptions, check] {
            if (check->parsed()) return runCheck(*checkOptions);
            if (options->file.empty()) throw Error(ErrorKind::kUsage, "lsystem: a grammar FILE is required");
            return runDerive(*options);
          }};
}

}  // namespace proc::cli
