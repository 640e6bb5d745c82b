// proc: the command-line front end of libproc. main() wires the verbs, maps
// errors to exit codes (0 ok, 1 runtime failure, 2 bad usage or input,
// 128+N after signal N) and prints each error once, on stderr.
#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <new>
#include <string>
#include <string_view>
#include <vector>

#include "common.hpp"
#include "proc/core/error.hpp"
#include "proc/core/format.hpp"
#include "proc/core/signals.hpp"
#include "proc/core/types.hpp"
#include "verbs.hpp"

namespace {

// A parse error in the user's words: a mistyped verb or option is named,
// with the closest real one (edit distance ≤ 2), instead of CLI11's "A
// subcommand is required" or "The following arguments were not expected".
std::string explain(const CLI::App& app, const CLI::App* sub, int argc, char** argv,
                    const CLI::ParseError& e) {
  const bool extras = dynamic_cast<const CLI::ExtrasError*>(&e) != nullptr;
  const bool required = dynamic_cast<const CLI::RequiredError*>(&e) != nullptr;
  if (sub == &app && (extras || required)) {
    std::vector<std::string> verbs;
    for (const CLI::App* v : app.get_subcommands([](const CLI::App*) { return true; }))
      verbs.push_back(v->get_name());
    for (int i = 1; i < argc; ++i) {
      const std::string_view a = argv[i];
      if (a.empty() || a[0] == '-') continue;
      std::vector<std::string_view> names(verbs.begin(), verbs.end());
      std::string list;
      for (const auto& v : verbs) list += (list.empty() ? "" : ", ") + v;
      return proc::cat("unknown verb '", a, "'", proc::didYouMean(a, names), " (verbs: ", list, ")");
    }
    return e.what();
  }
  if (!extras) {
    // An enumerated value (CLI11's IsMember): "--simd: scalr not in {auto,scalar}".
    const std::string what = e.what();
    const auto in = what.find(" not in {"), colon = what.find(": ");
    if (in != std::string::npos && colon != std::string::npos && colon < in && what.back() == '}') {
      const std::string value = what.substr(colon + 2, in - colon - 2);
      const std::string set = what.substr(in + 9, what.size() - in - 10);
      std::vector<std::string> members;
      for (std::size_t a = 0; a <= set.size();) {
        const std::size_t b = std::min(set.find(',', a), set.size());
        members.push_back(set.substr(a, b - a));
        a = b + 1;
      }
      std::vector<std::string_view> names(members.begin(), members.end());
      return what + proc::didYouMean(value, names);
    }
    return what;
  }
  // Options of the verb and of the verbs above it.
  std::vector<std::string> known;
  for (const CLI::App* a = sub; a; a = a->get_parent())
    for (const CLI::Option* o : a->get_options([](const CLI::Option*) { return true; }))
      for (const std::string& l : o->get_lnames()) known.push_back("--" + l);
  for (const CLI::App* a = sub; a; a = a->get_parent())
    for (const CLI::Option* o : a->get_options([](const CLI::Option*) { return true; }))
      for (const std::string& s : o->get_snames()) known.push_back("-" + s);
  for (int i = 1; i < argc; ++i) {
    const std::string_view a = argv[i];
    if (a == "--") break;
    // A short option: one letter is too little to guess from.
    if (a.size() == 2 && a[0] == '-' && a[1] != '-' && !std::isdigit(static_cast<unsigned char>(a[1])) &&
        std::find(known.begin(), known.end(), a) == known.end())
      return proc::cat("unknown option '", a, "'");
    if (!a.starts_with("--") || a.size() == 2) continue;
    const std::string_view name = a.substr(0, a.find('='));
    if (std::find(known.begin(), known.end(), name) != known.end()) continue;
    std::vector<std::string_view> names(known.begin(), known.end());
    return proc::cat("unknown option '", name, "'", proc::didYouMean(name, names));
  }
  return e.what();
}

}  // namespace

int main(int argc, char** argv) {
  proc::installSignalHandlers();
  proc::cli::setCommandLine(argc, argv);
  CLI::App app{"proc: procedural content generator (libproc " + std::string(proc::kVersion) + ")"};
  app.name("proc");
  app.set_version_flag("--version", std::string("proc ") + proc::kVersion);
  app.require_subcommand(1, 1);
  app.footer("Run 'proc <verb> --help' for the options and examples of each verb.");

  std::vector<proc::cli::Verb> verbs;
  verbs.push_back(proc::cli::registerTerrain(app));
  verbs.push_back(proc::cli::registerNoise(app));
  verbs.push_back(proc::cli::registerLsystem(app));
  verbs.push_back(proc::cli::registerRender(app));
  verbs.push_back(proc::cli::registerPreview(app));
  verbs.push_back(proc::cli::registerFractal(app));
  verbs.push_back(proc::cli::registerInfo(app));
  verbs.push_back(proc::cli::registerCompletion(app));

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help and --version print and succeed; a usage error is one line
    // naming the verb, with where to look.
    if (e.get_exit_code() == 0) return app.exit(e);
    std::string verb = "proc";
    for (const CLI::App* sub = &app;;) {
      const auto parsed = sub->get_subcommands();
      if (parsed.empty()) break;
      sub = parsed.front();
      verb += " " + sub->get_name();
    }
    const CLI::App* deepest = &app;
    while (!deepest->get_subcommands().empty()) deepest = deepest->get_subcommands().front();
    std::cerr << verb << ": error: " << explain(app, deepest, argc, argv, e) << " (see '" << verb
              << " --help')\n";
    return 2;
  }
  for (const auto& verb : verbs) {
    if (!verb.command->parsed()) continue;
    std::string name = "proc " + verb.command->get_name();  // and its parsed subcommand
    for (const CLI::App* sub = verb.command; !sub->get_subcommands().empty();) {
      sub = sub->get_subcommands().front();
      name += " " + sub->get_name();
    }
    try {
      proc::cli::checkNumericOptions(*verb.command);
      const int code = verb.run();
      // Data on stdout counts as an output: a failed flush or close is an error.
      proc::cli::checkStdout();
      if (std::fclose(stdout) != 0) {
        std::cerr << name << ": error: stdout: cannot write: " << std::strerror(errno) << "\n";
        return 1;
      }
      return code;
    } catch (const proc::Error& e) {
      std::cerr << proc::cli::errorLine(name, e) << "\n";
      return e.exitCode();
    } catch (const std::bad_alloc&) {
      std::cerr << name << ": error: out of memory (lower --size or --memory-limit)\n";
      return 1;
    } catch (const std::exception& e) {
      std::cerr << name << ": error: " << e.what() << "\n";
      return 1;
    }
  }
  return 2;
}
