"""``python -m uavtraj.cli`` is the ``uavtraj`` command."""

from . import main

if __name__ == "__main__":
    raise SystemExit(main())
