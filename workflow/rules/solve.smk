# Solve stage: one manoeuvre, one model, one grid -> results/solutions/{maneuver}/{model}-NS{ns}-NI{ni}.nc
# (DESIGN sections 6-8). Which solves exist is config: solve.grids, solve.ns_study, solve.ni_study.
from rotorstudy.config import (
    maneuver_flight, solve_slice, solve_start, solve_wildcards, start_runs, start_study_runs,
    start_study_slice,
)

SOLUTION = "results/solutions/{maneuver}/{model}-NS{ns}-NI{ni}.nc"
START_STUDY_SOLUTION = "results/solutions/{maneuver}/starts/{model}-NS{ns}-NI{ni}-{start}.nc"


def solve_inputs(wildcards):
    """Trim and linear model of the manoeuvre's start flight, plus the warm-start solution."""
    flight = maneuver_flight(config, wildcards.maneuver)
    inputs = {"trim": f"results/trim/{flight}.nc", "linear": f"results/linear/{flight}.nc"}
    start = solve_start(config, wildcards.maneuver, wildcards.model, wildcards.ns, wildcards.ni)
    if start.startswith("warm:"):
        inputs["warm"] = f"results/solutions/{wildcards.maneuver}/{start[len('warm:'):]}.nc"
    return inputs


rule solve:
    input:
        unpack(solve_inputs),
    output:
        SOLUTION,
    log:
        "logs/solve/{maneuver}/{model}-NS{ns}-NI{ni}.log",
    benchmark:
        "benchmarks/out/solve/{maneuver}/{model}-NS{ns}-NI{ni}.tsv"
    params:
        config=lambda wildcards: solve_slice(config, wildcards.maneuver),
        start=lambda wildcards: solve_start(config, wildcards.maneuver, wildcards.model,
                                            wildcards.ns, wildcards.ni),
    wildcard_constraints:
        maneuver=r"[A-Za-z0-9_]+",
        model=r"M[1-4]",
        ns=r"[0-9]+",
        ni=r"[0-9]+",
    threads: 2
    resources:
        # M2 at NS1500: blocks 1500 x 44 x 44 doubles (23 MB) and sparse LU factors (~60 MB)
        mem_mb=lambda wildcards: 1000 + int(wildcards.ns) // 2,
        runtime=60,
    message:
        "Solve {wildcards.maneuver} with {wildcards.model} at NS{wildcards.ns}-NI{wildcards.ni}"
    script:
        "../scripts/solve.py"


def start_study_inputs(wildcards):
    """Trim and linear model of the start flight, plus the source run of a warm start."""
    flight = maneuver_flight(config, wildcards.maneuver)
    inputs = {"trim": f"results/trim/{flight}.nc", "linear": f"results/linear/{flight}.nc"}
    if wildcards.start != "impulsive":
        inputs["warm"] = f"results/solutions/{wildcards.maneuver}/{wildcards.start}.nc"
    return inputs


# The start studies (paper Fig. 9; the smallest NS per start): the same solve from the starts no
# grids run has.
rule solve_start_study:
    input:
        unpack(start_study_inputs),
    output:
        START_STUDY_SOLUTION,
    log:
        "logs/solve/{maneuver}/starts/{model}-NS{ns}-NI{ni}-{start}.log",
    benchmark:
        "benchmarks/out/solve/{maneuver}/starts/{model}-NS{ns}-NI{ni}-{start}.tsv"
    params:
        config=lambda wildcards: start_study_slice(config, wildcards.maneuver, wildcards.model,
                                                   wildcards.ns, wildcards.ni, wildcards.start),
        start=lambda wildcards: ("impulsive" if wildcards.start == "impulsive"
                                 else "warm:" + wildcards.start),
    wildcard_constraints:
        maneuver=r"[A-Za-z0-9_]+",
        model=r"M[1-4]",
        ns=r"[0-9]+",
        ni=r"[0-9]+",
        start=r"impulsive|M[1-4]-NS[0-9]+-NI[0-9]+",
    threads: 2
    resources:
        mem_mb=lambda wildcards: 1000 + int(wildcards.ns) // 2,
        runtime=60,
    message:
        "Solve {wildcards.maneuver} with {wildcards.model} at NS{wildcards.ns}-NI{wildcards.ni} "
        "from start {wildcards.start}"
    script:
        "../scripts/solve.py"
