"""Snakemake adapter of rule trim: trim at one flight condition, write results/trim/{flight}.nc."""
from rotorstudy import io, trim
from rotorstudy.log import setup_logging

setup_logging(snakemake.log[0])  # noqa: F821 (snakemake is injected by Snakemake)
config = snakemake.params.config  # noqa: F821 (the trim slice: aircraft, this flight, trim)
flight = snakemake.wildcards.flight  # noqa: F821
ds = trim.run(config, flight)
io.write_dataset(ds, snakemake.output[0], config=config, flight=flight)  # noqa: F821
