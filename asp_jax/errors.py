"""Errors caused by the user's input. The CLI prints ``str(err)`` as one line and exits with status 2."""


class UserError(Exception):
    """Bad input: a config, a file, a run directory. The message names what and why."""


class RunFileError(UserError, ValueError):
    """A run directory's file (``metrics.csv``, ``config.yaml``) that is not as the trainer writes it."""


class RunError(UserError):
    """A run that cannot start or continue (existing directory, mismatched checkpoint): one line."""
