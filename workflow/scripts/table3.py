"""Snakemake adapter of rule table3: results/linear/{flight}.nc -> Table 3 CSV and Markdown."""
from rotorstudy import inputs
from rotorstudy.log import setup_logging
from rotorstudy.report import eigenvalues

sm = snakemake  # noqa: F821 (snakemake is injected by Snakemake)
setup_logging(sm.log[0])
# checked: the linear model of this flight, written with its linear slice (params.config)
ds = inputs.read_linear(sm.input[0], sm.wildcards.flight, "M2", sm.params.config,
                        extra_vars=[v for v, _ in eigenvalues.TABLE3_COLUMNS.values()])
eigenvalues.write_table3(ds, sm.output.csv, sm.output.md, with_paper=sm.params.with_paper,
                         aircraft=sm.params.aircraft, source=sm.input[0])
