# The model-selection sweeps (config `sweeps`, planned by rotorstudy/config/sweeps.py): one job
# per point and model, the warm-start source as an input (Snakemake orders them, a cluster runs
# the rest in parallel); per sweep its points gathered into one file (model, value) and a table;
# over every sweep the map, the summary figure and the summary table.
from rotorstudy.config import (
    SWEEP_FIGURES, SWEEP_PATH, SWEEP_POINT_BENCHMARK, SWEEP_POINT_LOG, SWEEP_POINT_PATH,
    SWEEP_SUMMARY_TABLE, SWEEP_TABLE, VALUE_TAG_PATTERN, sweep_name_pattern,
    sweep_point_input_slices, sweep_point_inputs, sweep_point_job, sweep_point_paths,
    sweep_point_slice,
)


def sweep_settings(wildcards):
    """The sweep's configuration entry with its name (what its file and table depend on)."""
    return dict(config["sweeps"][wildcards.sweep], name=wildcards.sweep)


rule solve_sweep_point:
    input:
        unpack(lambda wildcards: sweep_point_inputs(config, wildcards.sweep, wildcards.model,
                                                    wildcards.value)),
    output:
        SWEEP_POINT_PATH,
    log:
        SWEEP_POINT_LOG,
    benchmark:
        SWEEP_POINT_BENCHMARK
    params:
        config=lambda wildcards: sweep_point_slice(config, wildcards.sweep, wildcards.value),
        start=lambda wildcards: sweep_point_job(config, wildcards.sweep, wildcards.model,
                                                wildcards.value)["start"],
        inputs=lambda wildcards: sweep_point_input_slices(config, wildcards.sweep,
                                                          wildcards.model, wildcards.value),
    wildcard_constraints:
        sweep=sweep_name_pattern(config),
        model=r"M[1-4]",
        value=VALUE_TAG_PATTERN,
    # one core each, sources and then the longest first, as the solves (rule solve): the
    # points' wall times are all measured alike, on one thread beside another job
    threads: 1
    priority: lambda wildcards: run_priority(SWEEP_POINT_PATH.format(**wildcards), wildcards.model)
    resources:
        mem_mb=lambda wildcards: 1000 + int(config["sweeps"][wildcards.sweep]["ns"]) // 2,
        runtime=30,
    message:
        "Sweep {wildcards.sweep}: {wildcards.model} at {wildcards.value}"
    script:
        "../scripts/sweep_point.py"


rule sweep_collect:
    input:
        lambda wildcards: sweep_point_paths(config, wildcards.sweep),
    output:
        nc=SWEEP_PATH,
        csv=SWEEP_TABLE.replace("{ext}", "csv"),
        md=SWEEP_TABLE.replace("{ext}", "md"),
    log:
        "logs/sweeps/{sweep}.log",
    params:
        sweep=sweep_settings,
    wildcard_constraints:
        sweep=sweep_name_pattern(config),
    threads: 1
    resources:
        mem_mb=1000,
        runtime=5,
    message:
        "Sweep {wildcards.sweep}: differences to the reference, per model and value"
    script:
        "../scripts/sweep_collect.py"


rule sweep_map:
    input:
        [SWEEP_PATH.format(sweep=name) for name in config.get("sweeps", {})],
    output:
        map=report(SWEEP_FIGURES["map"], caption="../report/sweep_map.rst",
                   category="Model selection"),
        summary=report(SWEEP_FIGURES["summary"], caption="../report/sweep_summary.rst",
                       category="Model selection"),
        csv=SWEEP_SUMMARY_TABLE.replace("{ext}", "csv"),
        md=SWEEP_SUMMARY_TABLE.replace("{ext}", "md"),
    log:
        "logs/sweep_map.log",      # outside logs/sweeps/: a sweep may be named map
    threads: 1
    resources:
        mem_mb=1000,
        runtime=5,
    message:
        "The model-selection map and its summary"
    script:
        "../scripts/sweep_map.py"
