"""Grammars that grow without bound, under a memory limit given or found
(--memory-limit, ulimit -v): refused at the step that would pass the limit,
with the peak RSS within the limit."""

from hostile import Case

MiB = 1 << 20
# Peak RSS allowed above the limit: the program itself (code, libraries,
# thread stacks), measured at about 10 MiB.
SLACK = 48 * MiB

PARAMETRIC = "axiom: A(1)\niterations: 40\nA(x) -> A(x+1) F(x) A(x*0.5)\n"
STOCHASTIC = "axiom: A\niterations: 40\nA ->(0.5) A A\nA ->(0.5) A B A\n"
CONTEXTUAL = "axiom: A B\niterations: 40\nA < B -> B B\nB -> A B\nA -> A B\n"
CONDITIONAL = "axiom: A(0)\niterations: 60\nA(x) : x >= 0 -> A(x+1) A(x-1)\n"


def limited(name: str, grammar: str, limit_mib: int) -> Case:
    return Case(name, ["lsystem", "g.lsys", "--memory-limit", f"{limit_mib}M", "--quiet"], exit=1,
                files={"g.lsys": grammar}, message=r"step \d+ .*more than the memory limit of",
                memory_cap=limit_mib * MiB + SLACK, timeout=20)


CASES = [
    limited("parametric_growth", PARAMETRIC, 256),
    limited("stochastic_growth", STOCHASTIC, 256),
    limited("contextual_growth", CONTEXTUAL, 256),
    limited("conditional_growth", CONDITIONAL, 256),
    # No --memory-limit: the default honours ulimit -v.
    Case("default_limit_honours_ulimit_v", ["lsystem", "g.lsys", "--quiet"], exit=1,
         files={"g.lsys": PARAMETRIC}, message=r"more than the memory limit of", rlimit_as=1024 * MiB,
         memory_cap=1024 * MiB, timeout=20),
]
