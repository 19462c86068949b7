"""Errors that the command line reports as one line on stderr with exit code 2."""


class ConfigError(ValueError):
    """Bad user input: an unknown name, a malformed file, a non-physical value, a bad path.

    The message names what is wrong and where (file and field); the command line prints it
    on one line and exits with status 2, without a traceback.
    """


class UnrepresentableParams(ConfigError):  # noqa: N818 - the name runs record
    """A parameter set that a plant cannot represent (e.g. a negative inertia in MuJoCo).

    Raised per run with the reason; ``reproduce`` and campaigns record it and carry on.
    """
