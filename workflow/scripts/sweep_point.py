"""Snakemake adapter of rule solve_sweep_point: one sweep point, one model -> results/sweeps/..."""
from pathlib import Path

from rotorstudy import io, sweep
from rotorstudy.log import setup_logging

sm = snakemake  # noqa: F821 (snakemake is injected by Snakemake)
setup_logging(sm.log[0])
cfg, wc = sm.params.config, sm.wildcards             # config: the sweep point's slice
paths = dict(sm.input.items())
# every input checked (flight, config hash, coordinates, finite values; the warm start is the
# planned sweep solve) before the solve
linear, trim, warm = sweep.read_point_inputs(paths, sm.params.inputs, cfg, wc.model)
ds = sweep.run_point(cfg, wc.model, linear, warm=warm,
                     source=Path(paths["warm"]).stem if warm is not None else None,
                     threads=sm.threads, trim_ds=trim)
ds.attrs["start_policy"] = str(sm.params.start)
io.write_dataset(ds, sm.output[0], config=cfg, maneuver=cfg["sweep_point"]["maneuver"],
                 model=wc.model)
