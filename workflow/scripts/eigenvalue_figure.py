"""Snakemake adapter of rule eigenvalue_figure: results/linear/{flight}.nc -> PNG."""
from rotorstudy import io, report
from rotorstudy.log import setup_logging

setup_logging(snakemake.log[0])  # noqa: F821 (snakemake is injected by Snakemake)
ds = io.read_dataset(snakemake.input[0], expect_vars=tuple(v for v, _ in  # noqa: F821
                                                           report.TABLE3_COLUMNS.values()))
report.eigenvalue_figure(ds, snakemake.output[0],  # noqa: F821
                         with_paper=snakemake.params.with_paper)  # noqa: F821
