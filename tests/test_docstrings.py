"""Every callable that ``import aseismic as asc`` exports has a numpydoc docstring: Parameters naming
every argument of its signature (a callable that takes none needs no Parameters), Returns
(functions, not classes), and Examples (which run as doctests); and the API reference
(docs/api/index.rst) lists every exported name."""

import inspect
import re
import warnings
from pathlib import Path

import pytest
from numpydoc.docscrape import ClassDoc, FunctionDoc

import aseismic as asc

INDEX = Path(__file__).parents[1] / "docs" / "api" / "index.rst"
# classes and functions: a type alias (``DamperModel``, a Union) has no docstring of its own
CALLABLES = sorted(name for name in asc.__all__
                   if inspect.isclass(getattr(asc, name)) or inspect.isroutine(getattr(asc, name)))


def _doc(obj):
    with warnings.catch_warnings():  # numpydoc warns on sections it does not know; the checks below say what is wrong
        warnings.simplefilter("ignore")
        return ClassDoc(obj) if inspect.isclass(obj) else FunctionDoc(obj)


def _arguments(obj) -> list[str]:
    parameters = inspect.signature(obj).parameters.values()
    return [p.name for p in parameters if p.name != "self" and p.kind not in (p.VAR_POSITIONAL, p.VAR_KEYWORD)]


def _problems(name: str) -> list[str]:
    obj = getattr(asc, name)
    doc, arguments = _doc(obj), _arguments(obj)
    required = (["Parameters"] if arguments else []) + ([] if inspect.isclass(obj) else ["Returns"]) + ["Examples"]
    problems = [f"no {section} section" for section in required if not doc[section]]
    documented = {part.strip() for entry in doc["Parameters"] for part in entry.name.split(",")}
    undocumented = [argument for argument in arguments if argument not in documented]
    return problems + ([f"Parameters does not name {undocumented}"] if undocumented else [])


@pytest.mark.parametrize("name", CALLABLES)
def test_the_docstring_has_its_sections_and_names_every_argument(name):
    assert not _problems(name), f"asc.{name}: {'; '.join(_problems(name))}"


def test_the_reference_lists_every_exported_name():
    listed = re.findall(r"^   aseismic\.(\w+)$", INDEX.read_text(), flags=re.MULTILINE)
    assert sorted(listed) == sorted(set(listed)) == asc.__all__
