"""The exceptions of gleanmer_vp: each carries the one-line message the command line prints."""


class GleanmerError(Exception):
    """Base of every gleanmer_vp exception."""


class InputError(GleanmerError, ValueError):
    """A bad argument: unknown scenario, frames <= 0, `set` not a dict, a bad golden option."""


class ConfigError(GleanmerError, ValueError):
    """gleanmer-vp refused the configuration (unknown key, bad value, cross-field check).

    ``str(e)`` is the line gleanmer-vp printed, e.g. ``gleanmer-vp: --set: unknown key
    'accel.cache.size_kbb' (did you mean 'accel.cache.size_kb'?)``; ``exit_code`` is 120.
    """

    def __init__(self, message, exit_code=120, command=None):
        super().__init__(message)
        self.message = message
        self.exit_code = exit_code
        self.command = command


class RunError(GleanmerError, RuntimeError):
    """A gleanmer-vp run (or sweep) failed: ``exit_code`` and its last error line on stderr ``message``."""

    def __init__(self, message, exit_code, command=None, stderr="", rows=None):
        super().__init__(f"{message} (exit code {exit_code})")
        self.message = message
        self.exit_code = exit_code
        self.command = command
        self.stderr = stderr
        self.rows = rows  # sweep(): every point's row, the failed ones included


class MapFullError(GleanmerError, RuntimeError):
    """The golden model's map outgrew capacity_kb."""
