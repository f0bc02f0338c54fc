"""Snakemake adapter of rule iteration_cost: bob-up solutions -> results/tables/iteration_cost.*."""
from rotorstudy import figures
from rotorstudy.log import setup_logging

setup_logging(snakemake.log[0])  # noqa: F821 (snakemake is injected by Snakemake)
figures.write_iteration_cost_table(list(snakemake.input), snakemake.output.csv,  # noqa: F821
                                   snakemake.output.md)  # noqa: F821
