// proc: the command-line front end of libproc. main() wires the verbs, maps
// errors to exit codes (0 ok, 1 runtime failure, 2 bad usage or input,
// 128+N after signal N) and prints each error once, on stderr.
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <new>
#include <string>
#include <vector>

#include "common.hpp"
#include "proc/core/error.hpp"
#include "proc/core/signals.hpp"
#include "proc/core/types.hpp"
#include "verbs.hpp"

int main(int argc, char** argv) {
  proc::installSignalHandlers();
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
    std::cerr << verb << ": error: " << e.what() << " (see '" << verb << " --help')\n";
    return 2;
  }
  for (const auto& verb : verbs) {
    if (!verb.command->parsed()) continue;
    const std::string name = "proc " + verb.command->get_name();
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
      std::cerr << name << ": error: " << e.what() << "\n";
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
