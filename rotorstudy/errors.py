"""Exceptions raised for bad input, before any computation starts."""


class ConfigError(ValueError):
    """A configuration or aircraft file is malformed or non-physical.

    The message always names the offending key (dotted path), the value and what is allowed.
    """


class InputFileError(ValueError):
    """An input NetCDF file is missing, corrupt or does not match what the stage expects."""
