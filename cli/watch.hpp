// --watch: run a verb again whenever a file it reads changes (inotify), for
// the edit-and-look loop of grammar and scene authoring.
#pragma once

#include <functional>
#include <string>
#include <vector>

namespace proc::cli {

/// Runs `once`, then again each time one of the files `inputs()` names
/// changes (asked anew before each run: an edited scene may name other
/// files), until a signal ends the process (exit 128+N). Each run's summary
/// shows its stages' times. A run that fails on its input (a bad edit) or on
/// a limit prints its error line and the loop waits for the next change —
/// outputs are replaced only by a run that succeeds, so the last good ones
/// stay. A usage error ends the loop (exit 2), as without --watch.
/// `maxRuns` > 0 stops after that many runs (tests).
int watchLoop(const std::string& verb, const std::function<int()>& once,
              const std::function<std::vector<std::string>()>& inputs, int maxRuns = 0);

}  // namespace proc::cli
