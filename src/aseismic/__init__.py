"""aseismic: seismic structural control with acceleration feedback."""

from importlib.metadata import PackageNotFoundError, version

try:
    __version__ = version("aseismic")
except PackageNotFoundError:  # running from a source tree that is not installed
    __version__ = "0.0.0+unknown"
