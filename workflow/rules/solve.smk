# Solve stage: one manoeuvre, one model, one grid -> SOLUTION_PATH (DESIGN sections 6-8). Which
# solves exist, their files and their starts come from the run planner (rotorstudy.config.plan):
# solve.grids and the run studies, and the start studies (rule solve_start_study).
# Every input file is checked before the solve (rotorstudy.inputs.read_solve_inputs): params
# `inputs` holds the configuration slices the trim, linear and warm-start files were written
# with, so a stale or swapped file is refused by its config hash.
from rotorstudy.config import (
    SOLUTION_PATH, SOLVE_BENCHMARK, SOLVE_LOG, START_STUDY_BENCHMARK, START_STUDY_LOG,
    START_STUDY_PATH, START_TAG_PATTERN, planned_start, solve_input_slices, solve_inputs,
    solve_slice, solve_wildcards, start_runs, start_study_runs, start_study_slice, sweep_jobs,
    warm_sources,
)


def solve_run_inputs(wildcards):
    """Trim and linear model of the manoeuvre's start flight, plus the warm-start solution."""
    return solve_inputs(config, wildcards.maneuver, wildcards.model, wildcards.ns, wildcards.ni)


# Threads and order. Every solve takes one core, so two run side by side on 2 cores: with two
# threads a solve keeps the second core busy only in its segment integrations (about 1.9x one
# thread's speed there), not in its start-up, reading, sparse LU and writing; and a two-thread
# job waits until both cores are free at once, which a stream of one-core jobs leaves only at
# the end. A solution file records its threads: its wall times (Figs. 19-20) depend on them and
# on the job beside it. Snakemake (without an ILP solver installed, its greedy scheduler) starts
# the ready jobs of highest priority first: the solves other solves start from, then the longest
# (M3, then M4), so that no long solve is left to run alone at the end. The README ("What it
# measures here") has the study's times with this order and with the alternatives tried.
WARM_SOURCES = frozenset(warm_sources(config)) | {
    job["source"] for job in sweep_jobs(config) if job["source"] is not None}
LONGEST_FIRST = {"M3": 2, "M4": 1}


def run_priority(path, model):
    """Scheduling priority of the solve that writes ``path`` with ``model`` (higher first)."""
    return 3 if path in WARM_SOURCES else LONGEST_FIRST.get(model, 0)


def solve_priority(wildcards):
    return run_priority(SOLUTION_PATH.format(maneuver=wildcards.maneuver, model=wildcards.model,
                                             ns=wildcards.ns, ni=wildcards.ni), wildcards.model)


def solve_run_start(wildcards):
    """The run's start as the configuration writes it (impulsive, warm:M1-NS1500-NI6)."""
    return planned_start(config, wildcards.maneuver, wildcards.model, wildcards.ns,
                         wildcards.ni).spec


rule solve:
    input:
        unpack(solve_run_inputs),
    output:
        SOLUTION_PATH,
    log:
        SOLVE_LOG,
    benchmark:
        SOLVE_BENCHMARK
    params:
        config=lambda wildcards: solve_slice(config, wildcards.maneuver),
        start=solve_run_start,
        inputs=lambda wildcards: solve_input_slices(config, wildcards.maneuver),
    wildcard_constraints:
        maneuver=r"[A-Za-z0-9_]+",
        model=r"M[1-4]",
        ns=r"[0-9]+",
        ni=r"[0-9]+",
    threads: 1
    priority: solve_priority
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
    return solve_inputs(config, wildcards.maneuver, wildcards.model, wildcards.ns, wildcards.ni,
                        tag=wildcards.start)


# The start studies (paper Fig. 9; the smallest NS per start): the same solve from the starts no
# grids run has.
rule solve_start_study:
    input:
        unpack(start_study_inputs),
    output:
        START_STUDY_PATH,
    log:
        START_STUDY_LOG,
    benchmark:
        START_STUDY_BENCHMARK
    params:
        config=lambda wildcards: start_study_slice(config, wildcards.maneuver, wildcards.model,
                                                   wildcards.ns, wildcards.ni, wildcards.start),
        start=lambda wildcards: planned_start(config, wildcards.maneuver, wildcards.model,
                                              wildcards.ns, wildcards.ni,
                                              tag=wildcards.start).spec,
        inputs=lambda wildcards: solve_input_slices(config, wildcards.maneuver),
    wildcard_constraints:
        maneuver=r"[A-Za-z0-9_]+",
        model=r"M[1-4]",
        ns=r"[0-9]+",
        ni=r"[0-9]+",
        start=START_TAG_PATTERN,
    threads: 1
    priority: lambda wildcards: LONGEST_FIRST.get(wildcards.model, 0)     # no solve starts from these
    resources:
        mem_mb=lambda wildcards: 1000 + int(wildcards.ns) // 2,
        runtime=60,
    message:
        "Solve {wildcards.maneuver} with {wildcards.model} at NS{wildcards.ns}-NI{wildcards.ni} "
        "from start {wildcards.start}"
    script:
        "../scripts/solve.py"
