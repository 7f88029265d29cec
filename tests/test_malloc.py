"""Large temporary arrays in workers that trim memory eagerly (Dask's MALLOC_TRIM_THRESHOLD_).

Held by glibc's own count of mapped blocks (``mallinfo2``) in a fresh process started as
Dask starts its workers: a large temporary is a fresh mapping outside
:func:`dlfkit._malloc.large_arrays` and heap inside it; and the process's own setting is back
after.
"""

from __future__ import annotations

import os
import subprocess
import sys

import pytest

SCRIPT = r"""
import ctypes, numpy as np
from dlfkit._malloc import large_arrays, _STATE

class Info(ctypes.Structure):
    _fields_ = [(n, ctypes.c_size_t) for n in ("arena", "ordblks", "smblks", "hblks", "hblkhd",
                                                "usmblks", "fsmblks", "uordblks", "fordblks",
                                                "keepcost")]
libc = ctypes.CDLL("libc.so.6")
libc.mallinfo2.restype = Info

def mapped_while_alive():
    # blocks served by a fresh mmap while a 4 MiB array is alive
    before = libc.mallinfo2().hblks
    a = np.ones(4 * 1024 * 1024 // 8)
    n = libc.mallinfo2().hblks - before
    del a
    return n

outside = mapped_while_alive()
with large_arrays():
    inside = mapped_while_alive()
    with large_arrays():                       # nested: still lifted
        nested = mapped_while_alive()
after = mapped_while_alive()
print(outside, inside, nested, after, _STATE["depth"])
"""


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="glibc's mallopt")
def test_large_temporaries_reuse_the_heap_inside_and_not_outside():
    env = {**os.environ, "MALLOC_TRIM_THRESHOLD_": "65536"}
    out = subprocess.run([sys.executable, "-c", SCRIPT], env=env, capture_output=True,
                         text=True, check=True).stdout.split()
    outside, inside, nested, after, depth = (int(v) for v in out)
    assert outside == 1                         # a fresh mapping, faulted in page by page
    assert inside == 0 and nested == 0          # the heap, reused
    assert after == 1                           # the worker's own setting is back
    assert depth == 0


def test_nothing_changes_where_no_threshold_was_set():
    env = {k: v for k, v in os.environ.items() if k != "MALLOC_TRIM_THRESHOLD_"}
    code = ("from dlfkit._malloc import large_arrays, _STATE\n"
            "with large_arrays():\n    print(_STATE['depth'], _STATE['libc'])")
    out = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True,
                         check=True).stdout.split()
    assert out == ["0", "None"]                 # not even the C library was looked up
