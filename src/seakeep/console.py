"""The ``seakeep`` console script: the environment a command starts in, then the CLI.

Imported before numpy, so it holds nothing but the standard library. A run is
single-threaded in BLAS (:mod:`seakeep.threads`: the parallelism is across runs and worker
processes), so the BLAS libraries are started with ``SEAKEEP_BLAS_THREADS`` threads (default
1) unless ``OPENBLAS_NUM_THREADS`` or ``MKL_NUM_THREADS`` is set: a pool of idle BLAS threads
per library (numpy and scipy each load their own OpenBLAS) costs 0.1-0.2 s of CPU at start-up
and competes with the other runs of a batch. Worker processes inherit it.
"""

from __future__ import annotations

import os

__all__ = ["main"]

_BLAS_VARS = ("OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS")


def blas_environment(environ=os.environ) -> None:
    """Set the BLAS thread variables that are not set yet (see the module docstring)."""
    raw = environ.get("SEAKEEP_BLAS_THREADS", "").strip()
    threads = raw if raw.isdigit() and int(raw) >= 1 else "1"
    for var in _BLAS_VARS:
        environ.setdefault(var, threads)


def main():
    blas_environment()
    from .cli import main as cli_main

    return cli_main()
