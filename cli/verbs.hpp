// The verbs of `proc`. Each registers its subcommand and returns the function
// that runs it once the command line has been parsed.
#pragma once

#include <functional>

#include <CLI/CLI.hpp>

namespace proc::cli {

struct Verb {
  CLI::App* command = nullptr;
  std::function<int()> run;
};

Verb registerTerrain(CLI::App& app);
Verb registerNoise(CLI::App& app);
Verb registerLsystem(CLI::App& app);
Verb registerRender(CLI::App& app);
Verb registerPreview(CLI::App& app);
Verb registerFractal(CLI::App& app);
Verb registerInfo(CLI::App& app);
/// `proc completion SHELL`: reads the whole command line definition.
Verb registerCompletion(CLI::App& app);

}  // namespace proc::cli
