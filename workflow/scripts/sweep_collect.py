"""Snakemake adapter of rule sweep_collect: a sweep's solutions -> results/sweeps/{sweep}.nc and
its table."""
from rotorstudy import io
from rotorstudy.log import setup_logging
from rotorstudy.report import sweep_metrics, sweep_report

sm = snakemake  # noqa: F821 (snakemake is injected by Snakemake)
setup_logging(sm.log[0])
datasets = [io.read_dataset(p, expect_vars=("x", "u", "reduced")) for p in sm.input]
ds = sweep_metrics.sweep_dataset(datasets, sm.params.sweep)
io.write_dataset(ds, sm.output.nc, config=sm.params.sweep)
sweep_report.write_sweep_table(ds, sm.output.csv, sm.output.md)
