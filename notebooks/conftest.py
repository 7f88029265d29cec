"""For ``pytest --nbval-lax notebooks/``: the kernels must import this checkout's dlfkit.

nbval starts each kernel in this folder, so a relative ``PYTHONPATH=.`` (or none, without an
editable install) would miss the package. Make the repository root an absolute entry of
``PYTHONPATH`` before any kernel starts. Use ``--nbval-current-env`` so that the kernel is the
Python running pytest, whatever kernelspecs the user has installed.
"""

import os
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]

_paths = [str(Path(p).resolve()) for p in os.environ.get("PYTHONPATH", "").split(os.pathsep) if p]
if str(ROOT) not in _paths:
    _paths.insert(0, str(ROOT))
os.environ["PYTHONPATH"] = os.pathsep.join(_paths)
os.environ.setdefault("OMP_NUM_THREADS", "1")
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
