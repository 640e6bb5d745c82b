// `proc lsystem check`: warnings about a grammar that parses but probably
// does not do what its author meant.
#pragma once

#include <string>
#include <vector>

#include "proc/lsystem/grammar.hpp"

namespace proc::lsystem {

/// One line per finding, "file:line:col: warning: …", in file order:
///  - rules that can never apply (their predecessor never occurs in the
///    derivation, or an earlier unconditional rule always wins);
///  - stochastic predecessors whose weights do not sum to 1 (they are
///    normalised);
///  - context rules that can never match (a context module that never
///    occurs, or one that is in `ignore:` and so always skipped);
///  - symbols that occur but nothing rewrites, interprets or draws.
std::vector<std::string> lint(const Grammar& g);

}  // namespace proc::lsystem
