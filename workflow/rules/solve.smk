# Solve stage: one manoeuvre, one model, one grid -> results/solutions/{maneuver}/{model}-NS{ns}-NI{ni}.nc
# (DESIGN sections 6-8). Which solves exist is config: solve.grids, solve.ns_study, solve.ni_study.
from rotorstudy.config import maneuver_flight, solve_slice, solve_start, solve_wildcards

SOLUTION = "results/solutions/{maneuver}/{model}-NS{ns}-NI{ni}.nc"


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
        runtime=30,
    message:
        "Solve {wildcards.maneuver} with {wildcards.model} at NS{wildcards.ns}-NI{wildcards.ni}"
    script:
        "../scripts/solve.py"
