"""The ensemble's run store: one JSON file per completed run, each written atomically.

Layout of a store directory::

    store.json                         # the store's identity: format and the study's digest
    runs/<key>.<digest>.json           # one completed run (its peaks and rms, or its failure)

``key`` names the run's place in the ensemble (``r003-a00-s0012-clipped-optimal``: record 3,
amplitude level 0, parameter sample 12, the strategy); ``digest`` hashes everything the run's
result depends on (the study, the record's samples, the amplitude, the sample's factors, the
strategy), so a changed config never reuses a stale run. A run is written to a temporary name and
renamed into place (:func:`aseismic.atomic.atomic_file`), so a killed ensemble leaves only whole
runs; files starting with ``.`` are such leftovers and are ignored. A run file that is truncated or
corrupt all the same (a disk fault: not JSON, or not the run its name says) is not a result:
:meth:`RunStore.checked` reports it (a :class:`CorruptRun` warning naming the file and what is wrong
with it), moves it aside to ``.corrupt-<name>`` and leaves the run to be computed again.

A store belongs to one study: opening it for a different study (structure, device, control or
design mode changed) is refused. Within one study, runs of other records, amplitudes or samples
may share the store; each ensemble reads exactly the runs of its own plan.
"""

from __future__ import annotations

import json
import os
import warnings
from pathlib import Path

from aseismic.atomic import atomic_file
from aseismic.errors import InputError

FORMAT = "aseismic-ensemble-store/1"
STATUSES = ("ok", "failed")
CORRUPT = ".corrupt-"


class CorruptRun(UserWarning):
    """A run file of the store that is truncated or corrupt; the run is computed again."""
IDENTITY = "store.json"
RUNS = "runs"


def run_file_name(key: str, digest: str) -> str:
    return f"{key}.{digest[:20]}.json"


class RunStore:
    """A run store directory (see the module docstring)."""

    def __init__(self, directory: Path):
        self.directory = Path(directory)
        self.runs = self.directory / RUNS

    @classmethod
    def check(cls, directory, study_digest: str, field: str = "output.store") -> "RunStore":
        """Refuse, before any work, a store of another study or a directory that is not a store."""
        store = cls(directory)
        path = store.directory
        if path.exists() and not path.is_dir():
            raise InputError(f"{path} exists and is not a directory", field=field)
        identity = path / IDENTITY
        if identity.is_file():
            try:
                found = json.loads(identity.read_text())
            except (OSError, ValueError) as exc:
                raise InputError(f"cannot read {identity} ({exc})", field=field) from None
            if found.get("format") != FORMAT:
                raise InputError(f"{path} is a store of format {found.get('format')!r}, not {FORMAT!r}", field=field)
            if found.get("study_digest") != study_digest:
                raise InputError(f"{path} holds runs of another study (its structure, device, control or design "
                                 "changed); remove the store or choose another output.store", field=field)
        elif path.is_dir() and any(path.iterdir()):
            raise InputError(f"{path} holds files but is not an ensemble store (no {IDENTITY}); choose another "
                             "output.store", field=field)
        ancestor = path.absolute()
        while not ancestor.exists():
            ancestor = ancestor.parent
        if not ancestor.is_dir() or not os.access(ancestor, os.W_OK):
            raise InputError(f"cannot write into {ancestor}", field=field)
        return store

    def create(self, study_digest: str, details: dict, field: str = "output.store") -> None:
        """Make the directory and its identity file (once; an existing identity is kept)."""
        try:
            self.runs.mkdir(parents=True, exist_ok=True)
        except OSError as exc:
            raise InputError(f"cannot make {self.runs}: {exc.strerror or exc}", field=field) from None
        identity = self.directory / IDENTITY
        if not identity.is_file():
            with atomic_file(identity, field) as temporary:
                temporary.write_text(json.dumps({"format": FORMAT, "study_digest": study_digest, **details},
                                                indent=2, default=str))

    def completed(self) -> set[str]:
        """File names of the completed runs."""
        if not self.runs.is_dir():
            return set()
        return {entry.name for entry in os.scandir(self.runs) if entry.name.endswith(".json")
                and not entry.name.startswith(".")}

    def load(self, key: str, digest: str) -> tuple[dict | None, str | None]:
        """The stored run ``key`` (``digest``) and None if it is whole, else None and what is wrong
        with its file: a whole run is JSON holding that key and digest, a status, and for a run that
        succeeded its peaks and rms."""
        path = self.runs / run_file_name(key, digest)
        try:
            result = json.loads(path.read_text())
        except (OSError, UnicodeDecodeError, ValueError) as exc:
            return None, f"not a JSON run ({' '.join(str(exc).split())})"
        if not isinstance(result, dict) or result.get("key") != key or result.get("digest") != digest:
            return None, "not the run its name says"
        if result.get("status") not in STATUSES:
            return None, f"no status (ok or failed), got {result.get('status')!r}"
        if result["status"] == "ok" and not all(isinstance(result.get(part), dict) for part in ("peaks", "rms")):
            return None, "a run that succeeded without its peaks and rms"
        return result, None

    def checked(self, specs) -> set[str]:
        """File names of the stored runs of ``specs`` (objects with ``key``, ``digest`` and
        ``file_name``) that are whole; each corrupt one is reported and moved aside (module docstring)."""
        stored, whole = self.completed(), set()
        for spec in specs:
            if spec.file_name not in stored:
                continue
            _, problem = self.load(spec.key, spec.digest)
            if problem is None:
                whole.add(spec.file_name)
                continue
            path = self.runs / spec.file_name
            warnings.warn(CorruptRun(f"output.store: the stored run {path} is truncated or corrupt ({problem}); it is "
                                     "computed again"), stacklevel=2)
            try:
                os.replace(path, path.with_name(f"{CORRUPT}{path.name}"))
            except OSError as exc:
                raise InputError(f"cannot move the corrupt run {path} aside: {exc.strerror or exc}",
                                 field="output.store") from None
        return whole

    def write(self, result: dict) -> Path:
        """Write one run's result atomically; its name comes from its ``key`` and ``digest``."""
        path = self.runs / run_file_name(result["key"], result["digest"])
        with atomic_file(path, "output.store") as temporary:
            temporary.write_text(json.dumps(result, allow_nan=True))
        return path

    def read(self, key: str, digest: str) -> dict:
        path = self.runs / run_file_name(key, digest)
        try:
            return json.loads(path.read_text())
        except (OSError, ValueError) as exc:
            raise InputError(f"cannot read the stored run {path} ({exc})", field="output.store") from None
