"""Caches of expensive, deterministic results (hydrodynamic coefficients), keyed by content.

A key is a SHA-256 digest of everything the result depends on (:func:`content_key`: the hull
geometry arrays, the draught, the CG height, the frequency grid, the water, the method), never
``id()`` of an object, so that equal inputs hit the cache across runs, sweep cells and
processes, and a recycled id can never return a stale entry. :class:`BoundedCache` keeps the
most recently used results in memory (a size limit, so a long-lived worker does not grow
without bound) and on disk under ``<cache folder>/<name>/`` (the convention the ``capytaine``
plugin uses for its BEM results), shared between processes and runs.

The cache folder (:func:`cache_root`) is per user: ``$XDG_CACHE_HOME/seakeep``, else
``~/.cache/seakeep``; ``SEAKEEP_CACHE=<folder>`` moves it and ``SEAKEEP_CACHE=off`` (or ``0``,
``none``, ``false``, ``no``) keeps everything in memory. The disk entries are bounded too:
at most ``SEAKEEP_CACHE_SIZE`` (default 1 GiB; ``500MB``, ``2GiB``, or a number of bytes), the
least recently used removed first. A disk entry's name also carries a digest of the installed
seakeep source (:func:`code_tag`), so an upgrade or an edited module never reads a result the
earlier code computed. A cache folder that cannot be written (read-only, full, no
permission) never fails a run: one warning, then the results are kept in memory only.
Cached results are immutable: never patch one.
"""

from __future__ import annotations

import hashlib
import math
import os
import pickle
import re
import tempfile
import warnings
from collections import OrderedDict
from collections.abc import Callable
from pathlib import Path
from typing import Any

import attrs
import numpy as np

__all__ = ["BoundedCache", "cache_root", "cache_limit", "cache_entries", "clear_cache", "code_tag",
           "content_key", "default_cache_root"]


def _feed(h, obj: Any) -> None:
    if isinstance(obj, np.ndarray):
        a = np.ascontiguousarray(obj)
        h.update(f"nd{a.dtype.str}{a.shape}".encode())
        h.update(a.tobytes())
    elif isinstance(obj, (list, tuple)):
        h.update(f"seq{len(obj)}(".encode())
        for v in obj:
            _feed(h, v)
        h.update(b")")
    elif isinstance(obj, dict):
        h.update(f"map{len(obj)}(".encode())
        for k in sorted(obj, key=str):
            _feed(h, str(k))
            _feed(h, obj[k])
        h.update(b")")
    elif isinstance(obj, float):
        h.update(b"f" + (repr(obj) if math.isfinite(obj) else str(obj)).encode())
    elif isinstance(obj, (bool, int, str, type(None))):
        h.update(f"{type(obj).__name__}:{obj!r}".encode())
    elif attrs.has(type(obj)):
        h.update(f"attrs:{type(obj).__qualname__}".encode())
        _feed(h, {a.name: getattr(obj, a.name) for a in attrs.fields(type(obj))})
    elif isinstance(obj, (np.floating, np.integer, np.bool_)):
        _feed(h, obj.item())
    else:
        raise TypeError(f"content_key cannot hash a {type(obj).__name__}")


def content_key(*parts: Any) -> str:
    """SHA-256 hex digest of ``parts`` (numbers, strings, arrays, sequences, dicts, attrs
    classes such as :class:`~seakeep.hull.model.Hull` and
    :class:`~seakeep.environment.Environment`, recursively)."""
    h = hashlib.sha256()
    _feed(h, parts)
    return h.hexdigest()


_OFF = ("off", "0", "none", "false", "no")
DEFAULT_LIMIT = 1 << 30  # bytes on disk, all entries together
_UNITS = {"": 1, "b": 1, "k": 1e3, "kb": 1e3, "kib": 1 << 10, "m": 1e6, "mb": 1e6,
          "mib": 1 << 20, "g": 1e9, "gb": 1e9, "gib": 1 << 30, "t": 1e12, "tb": 1e12,
          "tib": 1 << 40}


def default_cache_root() -> Path:
    """The per-user cache folder: ``$XDG_CACHE_HOME/seakeep``, else ``~/.cache/seakeep``."""
    xdg = os.environ.get("XDG_CACHE_HOME", "")
    return (Path(xdg) if xdg else Path.home() / ".cache") / "seakeep"


def cache_root() -> Path | None:
    """The disk cache folder: ``$SEAKEEP_CACHE`` when set, else :func:`default_cache_root`;
    None (memory only) when ``SEAKEEP_CACHE`` is ``off``, ``0``, ``none``, ``false`` or
    ``no``."""
    root = os.environ.get("SEAKEEP_CACHE", "").strip()
    if root.lower() in _OFF:
        return None
    return Path(root).expanduser() if root else default_cache_root()


def cache_limit() -> int:
    """The disk bound in bytes: ``$SEAKEEP_CACHE_SIZE`` (``500MB``, ``2GiB``, bytes), default
    1 GiB. A value that cannot be read warns once and keeps the default."""
    text = os.environ.get("SEAKEEP_CACHE_SIZE", "").strip()
    if not text:
        return DEFAULT_LIMIT
    m = re.fullmatch(r"([0-9]*\.?[0-9]+(?:[eE][+-]?[0-9]+)?)\s*([a-zA-Z]*)", text)
    if m and m.group(2).lower() in _UNITS:
        return int(float(m.group(1)) * _UNITS[m.group(2).lower()])
    _warn_once(f"SEAKEEP_CACHE_SIZE={text!r}: not a size (e.g. 500MB, 2GiB); using 1 GiB")
    return DEFAULT_LIMIT


_WARNED: set[str] = set()


def _warn_once(msg: str) -> None:
    if msg not in _WARNED:
        _WARNED.add(msg)
        warnings.warn(msg, RuntimeWarning, stacklevel=3)


_CODE_TAG: list[str] = []
# Modules downstream of every cached computation (commands, runners of many runs, result
# files, summaries, assessments, plots): editing them must not throw the set-up cache away.
_DOWNSTREAM = ("cli.py", "cli_common.py", "batch.py", "ensemble.py", "progress.py",
               "results.py", "plotting.py", "sweep_plots.py", "sweep", "post", "assess")


def code_tag() -> str:
    """A short digest of the installed seakeep: its version and the path, size and
    modification time of every module that can take part in a cached computation (a stat per
    file, no reading), so that an upgrade or an edited module keys new disk entries."""
    if not _CODE_TAG:
        from . import __version__

        pkg = Path(__file__).resolve().parent
        h = hashlib.sha256(__version__.encode())
        for f in sorted(pkg.rglob("*.py")):
            rel = f.relative_to(pkg)
            if rel.parts[0] in _DOWNSTREAM:
                continue
            st = f.stat()
            h.update(f"{rel}:{st.st_size}:{st.st_mtime_ns};".encode())
        _CODE_TAG.append(h.hexdigest()[:16])
    return _CODE_TAG[0]


def cache_entries(root: Path | None = None) -> list[tuple[Path, int, float]]:
    """``(path, bytes, last use)`` of every disk entry under ``root`` (default
    :func:`cache_root`), least recently used first."""
    root = cache_root() if root is None else Path(root)
    out = []
    if root is None or not root.is_dir():
        return out
    for f in root.glob("*/*.pkl"):
        try:
            st = f.stat()
        except OSError:  # removed by another process meanwhile
            continue
        out.append((f, st.st_size, st.st_mtime))
    out.sort(key=lambda e: e[2])
    return out


def clear_cache(root: Path | None = None) -> tuple[int, int]:
    """Remove every disk entry (``<root>/<name>/*.pkl`` and stray temporaries) under ``root``
    (default :func:`cache_root`); other files in the folder are left alone. Returns
    ``(files removed, bytes freed)``."""
    root = cache_root() if root is None else Path(root)
    n = freed = 0
    if root is None or not root.is_dir():
        return n, freed
    for f in [e[0] for e in cache_entries(root)] + list(root.glob("*/.*.pkl.*.tmp")):
        try:
            size = f.stat().st_size
            f.unlink()
        except OSError:
            continue
        n, freed = n + 1, freed + size
    return n, freed


def _evict(root: Path, limit: int) -> None:
    """Remove the least recently used entries until the folder holds at most ``limit``."""
    entries = cache_entries(root)
    total = sum(e[1] for e in entries)
    for path, size, _ in entries:
        if total <= limit:
            break
        try:
            path.unlink()
        except OSError:
            continue
        total -= size


class BoundedCache:
    """Least-recently-used cache of at most ``maxsize`` results in memory, and on disk under
    ``<cache_root()>/<name>/<key>-<code tag>.pkl`` when ``disk`` and the disk cache is on.

    Keys are :func:`content_key` digests. Disk entries are written atomically (temporary file
    in the target folder, fsync, rename); an unreadable one is recomputed; a folder that
    cannot be written warns once and the result stays in memory.
    """

    def __init__(self, name: str, maxsize: int = 16, disk: bool = True):
        if maxsize < 1:
            raise ValueError("maxsize must be at least 1")
        self.name, self.maxsize, self.disk = name, int(maxsize), bool(disk)
        self._items: OrderedDict[str, Any] = OrderedDict()
        self.hits = self.misses = 0

    def __len__(self) -> int:
        return len(self._items)

    def __contains__(self, key: str) -> bool:
        return key in self._items

    def clear(self) -> None:
        """Forget the in-memory entries (the disk ones stay)."""
        self._items.clear()

    def _path(self, key: str) -> Path | None:
        root = cache_root() if self.disk else None
        return None if root is None else root / self.name / f"{key}-{code_tag()}.pkl"

    def _put(self, key: str, value: Any) -> None:
        self._items[key] = value
        self._items.move_to_end(key)
        while len(self._items) > self.maxsize:
            self._items.popitem(last=False)

    def get(self, key: str, compute: Callable[[], Any]) -> Any:
        """The cached value of ``key``, else ``compute()`` (stored in memory and on disk)."""
        if key in self._items:
            self.hits += 1
            self._items.move_to_end(key)
            return self._items[key]
        path = self._path(key)
        if path is not None:
            value = _read(path)
            if value is not _MISSING:
                self.hits += 1
                self._put(key, value)
                return value
        self.misses += 1
        value = compute()
        self._put(key, value)
        if path is not None:
            _store(path, value)
        return value


_MISSING = object()


def _read(path: Path) -> Any:
    """The unpickled entry at ``path``, else ``_MISSING`` (absent, truncated, foreign or
    unreadable: recomputed). A hit marks the entry as recently used."""
    try:
        with open(path, "rb") as f:
            value = pickle.load(f)
    except Exception:  # noqa: BLE001 - absent, truncated, foreign, no permission: recompute
        return _MISSING
    try:
        os.utime(path)  # the eviction order is the last use
    except OSError:  # a read-only cache is still read
        pass
    return value


def _store(path: Path, value: Any) -> None:
    """Write the entry, then keep the folder within :func:`cache_limit`; never raises for the
    file system (a read-only or full cache warns once and the run goes on in memory)."""
    try:
        _write_atomic(path, pickle.dumps(value, protocol=pickle.HIGHEST_PROTOCOL))
    except OSError as exc:
        _warn_once(f"seakeep cache {path.parent.parent}: cannot write there "
                   f"({exc.strerror or exc}); results are kept in memory only (set "
                   f"SEAKEEP_CACHE to another folder, or SEAKEEP_CACHE=off)")
        return
    try:
        _evict(path.parent.parent, cache_limit())
    except OSError:  # pragma: no cover - a folder vanishing under us
        pass


def _write_atomic(path: Path, data: bytes) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    try:
        with os.fdopen(fd, "wb") as f:
            f.write(data)
            f.flush()
            os.fsync(f.fileno())
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise
