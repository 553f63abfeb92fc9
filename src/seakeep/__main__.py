"""``python -m seakeep``: the ``seakeep`` command (:mod:`seakeep.console`)."""

from .console import main

if __name__ == "__main__":  # pragma: no cover - the command itself
    main()
