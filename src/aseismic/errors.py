"""The package's exceptions. Every message names the offending field or value."""


class AseismicError(Exception):
    """Base class of every error raised on purpose by aseismic.

    ``field`` names the input (argument, config key, parameter) that is at fault, when there is one.
    """

    def __init__(self, message: str, field: str | None = None):
        self.field = field
        super().__init__(f"{field}: {message}" if field else message)


class InputError(AseismicError, ValueError):
    """A value given to a public function or in a configuration file is unusable."""


class DesignError(AseismicError):
    """A controller could not be designed (Riccati failure, unstabilizable plant, ...)."""


class IdentificationError(AseismicError):
    """A model could not be identified from the data given."""


class SimulationError(AseismicError):
    """A simulation could not be run or diverged."""
