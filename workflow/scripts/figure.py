"""Snakemake adapter of rule figure: solution files -> results/figures/{fig}.png."""
from rotorstudy import figures
from rotorstudy.log import setup_logging

setup_logging(snakemake.log[0])  # noqa: F821 (snakemake is injected by Snakemake)
figures.FIGURES[snakemake.wildcards.fig](list(snakemake.input), snakemake.output[0])  # noqa: F821
