"""The one exception type every lakecover core raises for bad input."""


class LakecoverError(Exception):
    """Bad input or an impossible request, with a one-line message saying what was wrong."""
