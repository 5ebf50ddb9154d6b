"""The report's one error type, in a module of its own: the package's __init__ imports it
before it knows whether numpy, pandas and bokeh are there (__main__ says so clearly if not)."""


class ReportError(Exception):
    """A directory that is not a finished replay, or a file in it that cannot be read."""
