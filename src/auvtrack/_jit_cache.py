"""Where numba keeps its compiled code, keyed by the sources that were compiled.

numba invalidates a cached function when its own file changes, but not when a
helper it inlines from another file does. We key the whole cache directory by a
hash of every compiled module of the package, so an edit anywhere gives a fresh
cache instead of a stale one. ``NUMBA_CACHE_DIR`` set by the user wins.
Must run before any ``@njit(cache=True)`` decorator of the package executes.

Cache entries are also validated on load (:func:`install_validation`). numba
trusts its cache files: a truncated file, a flipped bit or a half-written copy
from another tool gives an ``UnpicklingError``, an ``EOFError`` or an LLVM
"Invalid record" on every run until someone deletes the file by hand. For the
package's own functions each cache file carries a sha256 of its payload,
checked before anything is unpickled; an entry that fails the check, or fails
to load in any other way, is deleted with one warning line on stderr and the
function is compiled (and cached) again.
"""

from __future__ import annotations

import hashlib
import os
import pickle
import shutil
import sys
from pathlib import Path
from typing import Any

import numba

_numba_caching: Any
try:  # numba's private caching module: another numba may lack it
    from numba.core import caching as _numba_caching
except ImportError:  # pragma: no cover - another numba
    _numba_caching = None


def source_digest(root: Path) -> str:
    """sha256 (12 hex digits) over every .py file under ``root`` that uses numba."""
    h = hashlib.sha256()
    for path in sorted(root.rglob("*.py")):
        data = path.read_bytes()
        if b"njit" in data:
            h.update(str(path.relative_to(root)).encode())
            h.update(data)
    return h.hexdigest()[:12]


def kernel_tag(fn) -> str:
    """``""`` for a function of this package (covered by :func:`source_digest`), else
    ``"_"`` + 12 hex digits of its source file, so a compiled loop that inlines a kernel
    from another package (a plugin) is recompiled when that file changes."""
    path = Path(getattr(getattr(fn, "__code__", None), "co_filename", "") or "")
    try:
        if path.resolve().is_relative_to(Path(__file__).resolve().parent):
            return ""
        return "_" + hashlib.sha256(path.read_bytes()).hexdigest()[:12]
    except OSError:
        return ""  # no file (e.g. defined in a notebook): numba's own rules apply


KEEP = 5
"""How many source versions keep their compiled code (the most recently used ones)."""


def prune(base: Path, keep: int = KEEP) -> None:
    """Remove all but the ``keep`` most recently used cache directories under ``base``."""
    try:
        dirs = sorted(
            (d for d in base.iterdir() if d.is_dir()), key=lambda d: d.stat().st_mtime, reverse=True
        )
    except OSError:
        return
    for old in dirs[keep:]:
        shutil.rmtree(old, ignore_errors=True)


def configure() -> str:
    """Point numba's cache at a per-source-hash directory; return the directory."""
    if os.environ.get("NUMBA_CACHE_DIR"):
        return os.environ["NUMBA_CACHE_DIR"]
    base = Path(os.environ.get("XDG_CACHE_HOME", Path.home() / ".cache")) / "auvtrack" / "numba"
    target = base / source_digest(Path(__file__).parent)
    # numba.config makes its settings at import time from the environment (its _readenv):
    # attributes a static checker cannot see
    config: Any = numba.config
    try:
        target.mkdir(parents=True, exist_ok=True)
        os.utime(target)  # "recently used", for prune()
    except OSError:
        return config.CACHE_DIR  # read-only home: numba's own default
    prune(base)
    config.CACHE_DIR = str(target)
    return str(target)


# --- validation on load -------------------------------------------------------------

_MAGIC = b"auvtrack-cache-sha256\n"
_DIGEST = 32


class CorruptCacheEntry(Exception):
    """A cache file whose payload does not match its checksum."""


def seal(payload: bytes) -> bytes:
    """``payload`` prefixed with a marker and its sha256, as the package's cache files hold it."""
    return _MAGIC + hashlib.sha256(payload).digest() + payload


def unseal(data: bytes, path) -> bytes:
    """The payload of :func:`seal`; files without the marker (written by plain numba) pass
    as they are. Raises :class:`CorruptCacheEntry` when the checksum does not match."""
    if not data.startswith(_MAGIC):
        return data
    digest = data[len(_MAGIC) : len(_MAGIC) + _DIGEST]
    payload = data[len(_MAGIC) + _DIGEST :]
    if hashlib.sha256(payload).digest() != digest:
        raise CorruptCacheEntry(f"checksum mismatch in {path}")
    return payload


def _ours(cache) -> bool:
    module = getattr(getattr(cache, "_py_func", None), "__module__", "") or ""
    return module == "auvtrack" or module.startswith("auvtrack.")


def _discard(cache, exc: BaseException | None) -> None:
    """Delete every file of ``cache``'s function (index and data); say so unless ``exc`` is
    None."""
    cf = cache._cache_file
    index = Path(cf._index_path)
    stem = index.name[: -len(".nbi")]
    for path in [index, *index.parent.glob(f"{stem}.*.nbc")]:
        try:
            path.unlink()
        except OSError:
            pass  # gone already (another process repaired it) or unwritable: recompile anyway
    if exc is None:
        return
    name = getattr(cache._py_func, "__qualname__", "?")
    sys.stderr.write(
        f"auvtrack: warning: the compiled-code cache of {name} was unreadable "
        f"({type(exc).__name__}); deleted it and compiling again\n"
    )
    sys.stderr.flush()


def install_validation() -> bool:
    """Make numba validate the package's cache entries on load (see the module docstring).

    Returns False, changing nothing, when this numba lacks the internals it
    relies on (``numba.core.caching.Cache`` and ``IndexDataCacheFile``).
    """
    # numba's private caching classes, subclassed and patched at run time: Any to the checker
    base_file: Any
    cache_cls: Any
    if _numba_caching is None:  # pragma: no cover - another numba
        return False
    try:
        base_file = _numba_caching.IndexDataCacheFile
        cache_cls = _numba_caching.Cache
        orig_init, orig_load = cache_cls.__init__, cache_cls.load_overload
        orig_save = cache_cls.save_overload
    except AttributeError:  # pragma: no cover - another numba
        return False
    if not all(hasattr(base_file, a) for a in ("_load_index", "_load_data", "_dump", "_data_path")):
        return False  # pragma: no cover - another numba
    if getattr(cache_cls, "_auvtrack_validated", False):
        return True

    class CheckedFile(base_file):
        """numba's index + data files with a checksum around each payload."""

        def _dump(self, obj):
            return seal(super()._dump(obj))

        def _load_index(self):
            # numba's own _load_index, with the payload checked before it is unpickled
            try:
                with open(self._index_path, "rb") as f:
                    version = pickle.load(f)
                    data = f.read()
            except FileNotFoundError:
                return {}
            if version != self._version:
                return {}
            stamp, overloads = pickle.loads(unseal(data, self._index_path))
            return overloads if stamp == self._source_stamp else {}

        def _load_data(self, name):
            path = self._data_path(name)
            with open(path, "rb") as f:
                data = f.read()
            return pickle.loads(unseal(data, path))

    def __init__(self, py_func, *args, **kwargs):
        orig_init(self, py_func, *args, **kwargs)
        if _ours(self) and type(self._cache_file) is base_file:
            self._cache_file.__class__ = CheckedFile

    def load_overload(self, sig, target_context):
        if not _ours(self):
            return orig_load(self, sig, target_context)
        try:
            return orig_load(self, sig, target_context)
        except Exception as exc:  # noqa: BLE001 - any unreadable entry: recompile
            _discard(self, exc)
            return None  # numba compiles, then saves a fresh entry

    def save_overload(self, sig, data):
        if not _ours(self):
            return orig_save(self, sig, data)
        try:
            return orig_save(self, sig, data)
        except Exception:  # noqa: BLE001 - e.g. a corrupt index read before the save
            _discard(self, None)
            try:
                return orig_save(self, sig, data)
            except Exception:  # noqa: BLE001 - the compiled function works without a cache
                return None

    cache_cls.__init__ = __init__
    cache_cls.load_overload = load_overload
    cache_cls.save_overload = save_overload
    cache_cls._auvtrack_validated = True
    return True


CACHE_DIR = configure()
VALIDATING = install_validation()
