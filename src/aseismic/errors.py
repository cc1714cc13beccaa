"""The package's exceptions. Every message names the offending field or value."""

from __future__ import annotations

__all__ = ["AseismicError", "DesignError", "IdentificationError", "InputError", "InputTypeError", "SimulationError"]


class AseismicError(Exception):
    """Base class of every error raised on purpose by aseismic.

    ``field`` names the input (argument, config key, parameter) that is at fault, when there is one;
    ``message`` is what is wrong with it. ``str(error)`` is ``"field: message"``.
    """

    def __init__(self, message: str, field: str | None = None):
        self.message = message
        self.field = field
        super().__init__(f"{field}: {message}" if field else message)

    def with_field(self, field: str | None):
        """The same error (class and message) about ``field`` instead, e.g. the config key a
        function argument came from."""
        return type(self)(self.message, field=field)

    def within(self, prefix: str):
        """The same error with its field prefixed: ``prefix.field`` (just ``prefix`` when it has none)."""
        return self.with_field(f"{prefix}.{self.field}" if self.field else prefix)


class InputError(AseismicError, ValueError):
    """A value given to a public function or in a configuration file is unusable."""


class InputTypeError(InputError, TypeError):
    """A value given to a public function or in a configuration file is of the wrong type (text where
    a number belongs, a number where a table belongs). It is an :class:`InputError` (and so a
    ``ValueError``) and also a ``TypeError``, so either ``except`` catches it."""


class DesignError(AseismicError, RuntimeError):
    """A controller could not be designed (Riccati failure, unstabilizable plant, unstable loop, ...)."""


class IdentificationError(AseismicError, RuntimeError):
    """A model could not be identified from the data given."""


class SimulationError(AseismicError, RuntimeError):
    """A simulation could not be run or diverged."""
