"""Sphinx configuration of the API reference: ``python -m sphinx -W --keep-going -b html docs/api OUT``.

It documents the names ``import aseismic as asc`` exports, from their numpydoc docstrings
(autodoc + autosummary + numpydoc); ``pip install -e ".[docs]"`` installs what it needs.
"""

project = "aseismic"
author = "aseismic contributors"
extensions = ["sphinx.ext.autodoc", "sphinx.ext.autosummary", "numpydoc"]

autosummary_generate = True  # one page per name, under generated/ (written at build time, not kept)
autodoc_typehints = "none"  # the numpydoc Parameters sections give the types with their units
numpydoc_show_class_members = False  # a dataclass's fields are its Parameters
numpydoc_class_members_toctree = False
exclude_patterns = ["_build"]
html_theme = "alabaster"
