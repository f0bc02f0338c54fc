"""Snakemake adapter of rule solve_sweep_point: one sweep point, one model -> results/sweeps/..."""
from pathlib import Path

from rotorstudy import io, sweep
from rotorstudy.log import setup_logging

sm = snakemake  # noqa: F821 (snakemake is injected by Snakemake)
setup_logging(sm.log[0])
cfg, wc, inp = sm.params.config, sm.wildcards, sm.input  # config: the sweep point's slice
warm = io.read_dataset(inp.warm, expect_vars=("x", "costate", "u")) if "warm" in inp.keys() \
    else None
ds = sweep.run_point(cfg, wc.model, io.read_dataset(inp.linear), warm=warm,
                     source=Path(inp.warm).stem if warm is not None else None,
                     threads=sm.threads, trim_ds=io.read_dataset(inp.trim))
ds.attrs["start_policy"] = str(sm.params.start)
io.write_dataset(ds, sm.output[0], config=cfg, maneuver=cfg["sweep_point"]["maneuver"],
                 model=wc.model)
