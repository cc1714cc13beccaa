"""The package's exceptions. Every message names the offending field or value."""

from __future__ import annotations

__all__ = ["AseismicError", "DesignError", "IdentificationError", "InputError", "InputTypeError", "SimulationError"]


class AseismicError(Exception):
    """Base class of every error raised on purpose by aseismic.

    ``str(error)`` is ``"field: message"`` (just the message without a field); the two are kept as
    the attributes ``message`` and ``field``.

    Parameters
    ----------
    message : str
        What is wrong with the input, or what failed.
    field : str, optional
        The input at fault as the user wrote it (an argument, a config key such as ``fit.poles``,
        a parameter); None when no one input is.

    Examples
    --------
    >>> error = AseismicError("must be positive, got -1", field="dt")
    >>> str(error), error.field
    ('dt: must be positive, got -1', 'dt')
    >>> str(error.within("excitation"))
    'excitation.dt: must be positive, got -1'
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
    """A value given to a public function or in a configuration file is unusable; a ``ValueError``.

    Parameters
    ----------
    message : str
        What is wrong with the input, or what failed.
    field : str, optional
        The input at fault as the user wrote it (an argument, a config key such as ``fit.poles``,
        a parameter); None when no one input is.

    Examples
    --------
    >>> try:
    ...     raise InputError("must be positive, got 0", field="fs")
    ... except ValueError as error:
    ...     print(error)
    fs: must be positive, got 0
    """


class InputTypeError(InputError, TypeError):
    """A value given to a public function or in a configuration file is of the wrong type (text where
    a number belongs, a number where a table belongs). It is an :class:`InputError` (and so a
    ``ValueError``) and also a ``TypeError``, so either ``except`` catches it.

    Parameters
    ----------
    message : str
        What is wrong with the input, or what failed.
    field : str, optional
        The input at fault as the user wrote it (an argument, a config key such as ``fit.poles``,
        a parameter); None when no one input is.

    Examples
    --------
    >>> isinstance(InputTypeError("must be a number, got str", field="dt"), (TypeError, InputError))
    True
    """


class DesignError(AseismicError, RuntimeError):
    """A controller could not be designed (Riccati failure, unstabilizable plant, unstable loop, ...);
    a ``RuntimeError``.

    Parameters
    ----------
    message : str
        What is wrong with the input, or what failed.
    field : str, optional
        The input at fault as the user wrote it (an argument, a config key such as ``fit.poles``,
        a parameter); None when no one input is.

    Examples
    --------
    >>> isinstance(DesignError("the regulator Riccati equation has no stabilizing solution"), RuntimeError)
    True
    """


class IdentificationError(AseismicError, RuntimeError):
    """A model could not be identified from the data given; a ``RuntimeError``.

    Parameters
    ----------
    message : str
        What is wrong with the input, or what failed.
    field : str, optional
        The input at fault as the user wrote it (an argument, a config key such as ``fit.poles``,
        a parameter); None when no one input is.

    Examples
    --------
    >>> str(IdentificationError("no test excites the input", field="u"))
    'u: no test excites the input'
    """


class SimulationError(AseismicError, RuntimeError):
    """A simulation could not be run or diverged; a ``RuntimeError``.

    Parameters
    ----------
    message : str
        What is wrong with the input, or what failed.
    field : str, optional
        The input at fault as the user wrote it (an argument, a config key such as ``fit.poles``,
        a parameter); None when no one input is.

    Examples
    --------
    >>> isinstance(SimulationError("diverged at t = 1.2 s"), RuntimeError)
    True
    """
