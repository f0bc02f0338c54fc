"""Snakemake adapter of rule solve: one manoeuvre, model and grid -> results/solutions/...nc."""
from rotorstudy import inputs, io, solve
from rotorstudy.config import Start
from rotorstudy.log import setup_logging

sm = snakemake  # noqa: F821 (snakemake is injected by Snakemake)
setup_logging(sm.log[0])
cfg, wc = sm.params.config, sm.wildcards               # config: the solve slice
start = Start.parse(sm.params.start, wc.maneuver)       # parsed once, at the edge
# every input checked (flight, model, run, config hash, finite values) before the solve
linear, trim, warm = inputs.read_solve_inputs(dict(sm.input.items()), sm.params.inputs,
                                              wc.maneuver, wc.model, start)
ds = solve.run(cfg, wc.maneuver, wc.model, int(wc.ns), int(wc.ni), linear, start=start,
               warm=warm, threads=sm.threads, trim_ds=trim)
io.write_dataset(ds, sm.output[0], config=cfg, maneuver=wc.maneuver, model=wc.model)
