"""Numba set-up shared by the compiled kernels: choice of kernel, on-disk cache, compile time.

The compiled kernels are the default; the plain numpy implementations they replace stay as the
reference (tests compare the two): the pressure integration (:mod:`seakeep.pressure_kernel`)
and the wave influences of the Frank sections (:mod:`seakeep.hydro.frank_kernel`).
``SEAKEEP_KERNEL=numpy`` in the environment selects the reference everywhere a case file does
not choose explicitly (``[forces.fk] kernel = ...``).

Compiled machine code is cached on disk (numba ``cache=True``) so that only the very first run
on a machine pays the compile. Numba writes the cache next to the package; in a read-only
install (site-packages owned by root, a container image) that fails, so the cache goes to the
user cache directory instead (``$XDG_CACHE_HOME/seakeep/numba``, ``~/.cache/seakeep/numba``),
or a temporary directory when even that cannot be written. An explicit ``NUMBA_CACHE_DIR`` is
always respected. On CPUs with AVX-512 the kernels are compiled for 512-bit vectors (see
:func:`_wide_vector_features`; an explicit ``NUMBA_CPU_FEATURES`` is respected). Importing this module does not import numba; :func:`numba_module` does, once,
after fixing the cache directory.
"""

from __future__ import annotations

import logging
import os
import sys
import tempfile
import time
from pathlib import Path

__all__ = ["KERNELS", "kernel_choice", "cache_dir", "numba_module", "compile_report", "timed_compile"]

log = logging.getLogger("seakeep.jit")

KERNELS = ("numba", "numpy")
_ENV = "SEAKEEP_KERNEL"
_PACKAGE_DIR = Path(__file__).resolve().parent
#: seconds spent compiling (or loading from the cache) per kernel, filled by timed_compile
_COMPILE_TIMES: dict[str, dict] = {}


def kernel_choice(option: str | None = None) -> str:
    """The kernel to use: the case option if given, else ``$SEAKEEP_KERNEL``, else ``numba``;
    ``numpy`` when numba cannot be imported (logged once).

    Raises ValueError naming the variable for an unknown value (the case-file option is checked
    by its schema before it gets here).
    """
    if option:
        choice = option
    else:
        choice = os.environ.get(_ENV, "").strip().lower() or "numba"
        if choice not in KERNELS:
            raise ValueError(f"environment variable {_ENV}={os.environ[_ENV]!r}: must be one of "
                             f"{', '.join(KERNELS)}")
    if choice == "numba" and not _numba_importable():
        return "numpy"
    return choice


_IMPORTABLE: list[bool] = []


def _numba_importable() -> bool:
    if not _IMPORTABLE:
        try:
            numba_module()
            _IMPORTABLE.append(True)
        except ImportError as exc:
            log.warning("numba is not available (%s): using the numpy reference kernels", exc)
            _IMPORTABLE.append(False)
    return _IMPORTABLE[0]


def _writable(path: Path) -> bool:
    """True when files can be created in ``path`` (created if missing)."""
    try:
        path.mkdir(parents=True, exist_ok=True)
    except OSError:
        return False
    return os.access(path, os.W_OK | os.X_OK)


def _user_cache_root() -> Path:
    xdg = os.environ.get("XDG_CACHE_HOME")
    return Path(xdg) if xdg else Path.home() / ".cache"


def cache_dir(package_dir: Path = _PACKAGE_DIR, writable=_writable) -> Path | None:
    """Where numba should cache compiled kernels: None = numba's default (``__pycache__`` next
    to the package, used when it is writable or ``NUMBA_CACHE_DIR`` is set), else a user
    directory."""
    if os.environ.get("NUMBA_CACHE_DIR"):
        return None
    if writable(package_dir / "__pycache__"):
        return None
    for root in (_user_cache_root(), Path(tempfile.gettempdir())):
        candidate = root / "seakeep" / "numba"
        if writable(candidate):
            return candidate
    return None


def _wide_vector_features() -> str | None:
    """Host CPU features with 512-bit vectors allowed, on a CPU that has them, else None.

    LLVM tunes recent Intel CPUs to prefer 256-bit vectors even where AVX-512 exists; the wave
    loop of the pressure kernel is pure arithmetic and runs ~1.4x faster at full width. Only
    when numba is not imported yet (it reads the setting once) and the user has not chosen.
    """
    if os.environ.get("NUMBA_CPU_FEATURES") or "numba" in sys.modules:
        return None
    try:
        import llvmlite.binding as ll

        features = ll.get_host_cpu_features().flatten()
    except Exception:  # pragma: no cover - an exotic platform: keep numba's default
        return None
    if "+avx512f" not in features.split(","):
        return None
    return features + ",-prefer-256-bit"


_NUMBA = None


def numba_module():
    """``import numba`` with the cache directory fixed first (see the module docstring)."""
    global _NUMBA
    if _NUMBA is None:
        where = cache_dir()
        if where is not None:
            # numba reads the variable when a cached function is defined, not at call time
            os.environ["NUMBA_CACHE_DIR"] = str(where)
        wide = _wide_vector_features()
        if wide is not None:
            os.environ["NUMBA_CPU_FEATURES"] = wide
        t0 = time.perf_counter()
        import numba

        if where is not None:
            numba.config.CACHE_DIR = str(where)
        _NUMBA = numba
        log.debug("numba %s imported in %.2f s (cache: %s)", numba.__version__,
                  time.perf_counter() - t0, where or "next to the package")
    return _NUMBA


def timed_compile(name: str, dispatcher, *args):
    """Call ``dispatcher(*args)`` once and record how long it took (the compile, or loading
    the cached machine code, dominates the first call). Returns the call's result."""
    t0, c0 = time.perf_counter(), time.process_time()
    result = dispatcher(*args)
    seconds, cpu = time.perf_counter() - t0, time.process_time() - c0
    stats = getattr(dispatcher, "stats", None)
    hits = sum(getattr(stats, "cache_hits", {}).values()) if stats is not None else 0
    source = "cache" if hits else "compiled"
    _COMPILE_TIMES[name] = {"seconds": seconds, "cpu_seconds": cpu, "source": source}
    log.debug("kernel %s ready in %.2f s wall, %.2f s CPU (%s)", name, seconds, cpu, source)
    return result


def compile_report() -> dict:
    """``{kernel name: {"seconds": first-call wall time, "cpu_seconds": its CPU time,
    "source": "compiled" | "cache"}}``."""
    return {k: dict(v) for k, v in _COMPILE_TIMES.items()}
