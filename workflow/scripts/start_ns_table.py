"""Snakemake adapter of rule start_ns_table: start_ns_study solutions -> results/tables/start_ns_study.*."""
from rotorstudy import io, report
from rotorstudy.log import setup_logging

setup_logging(snakemake.log[0])  # noqa: F821 (snakemake is injected by Snakemake)
datasets = [io.read_dataset(path, expect_vars=("x", "u")) for path in snakemake.input]  # noqa: F821
report.write_start_ns_table(datasets, snakemake.output.csv, snakemake.output.md)  # noqa: F821
