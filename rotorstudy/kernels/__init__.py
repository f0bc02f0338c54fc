"""Numerical kernels: numba ``@njit`` functions on float64 arrays only.

Nothing in this package imports xarray, netCDF, matplotlib, YAML or snakemake. Parameters travel
as one flat float64 array built by :mod:`rotorstudy.aircraft`, indexed by the offsets of
:mod:`rotorstudy.kernels.params`.
"""
