"""aseismic: seismic structural control with acceleration feedback."""


def __getattr__(name: str):
    """``__version__``, read from the installed metadata on first use: importing ``importlib.metadata``
    is most of the package's import time, and the ``aseismic`` command's start-up is short so that
    an interrupt during it finds the command's handler already installed (``aseismic.cli``)."""
    if name != "__version__":
        raise AttributeError(f"module 'aseismic' has no attribute {name!r}")
    from importlib.metadata import PackageNotFoundError, version

    try:
        value = version("aseismic")
    except PackageNotFoundError:  # running from a source tree that is not installed
        value = "0.0.0+unknown"
    globals()["__version__"] = value
    return value
