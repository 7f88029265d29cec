"""Executing a notebook with papermill in a kernel of this very Python and this very dlfkit.

Left to themselves papermill and nbclient start whatever ``python3`` kernelspec the machine
has, which may be another Python without dlfkit, or another dlfkit than the checkout's.
"""

from __future__ import annotations

import os
from functools import lru_cache
from pathlib import Path

__all__ = ["current_env_kernel_manager", "execute_notebook"]


@lru_cache(maxsize=None)
def current_env_kernel_manager():
    """A kernel-manager class whose ``python3`` kernel is this interpreter (``sys.executable``).

    papermill and nbclient otherwise resolve ``python3`` through the kernelspecs on the
    machine, where a user-level spec can point at another Python without dlfkit.
    """
    import ipykernel.kernelspec as iks
    from jupyter_client.kernelspec import KernelSpec, KernelSpecManager
    from jupyter_client.manager import AsyncKernelManager
    from traitlets import default

    class CurrentEnvKernelSpecManager(KernelSpecManager):
        def get_kernel_spec(self, kernel_name):
            if kernel_name == "python3":
                spec = iks.get_kernel_dict()
                # the kernel's own start-up warnings (e.g. "running over TCP without
                # encryption", on loopback) are not the report's business
                spec["argv"] = [*spec["argv"], "--IPKernelApp.log_level=CRITICAL"]
                return KernelSpec(resource_dir=iks.RESOURCES, **spec)
            return super().get_kernel_spec(kernel_name)

    class CurrentEnvKernelManager(AsyncKernelManager):
        @default("kernel_spec_manager")
        def _kernel_spec_manager_default(self):
            return CurrentEnvKernelSpecManager(data_dir=self.data_dir)

    return CurrentEnvKernelManager


def _kernel_env() -> dict:
    """Environment for kernels: they must import this very dlfkit, even from a plain checkout."""
    env = dict(os.environ)
    root = str(Path(__file__).resolve().parents[3])   # the folder holding dlfkit/
    paths = [p for p in env.get("PYTHONPATH", "").split(os.pathsep) if p]
    import site
    site_dirs = set(site.getsitepackages() + [site.getusersitepackages()])
    if root not in site_dirs and root not in [str(Path(p).resolve()) for p in paths]:
        env["PYTHONPATH"] = os.pathsep.join([root] + paths)
    env.setdefault("OMP_NUM_THREADS", "1")
    env.setdefault("OPENBLAS_NUM_THREADS", "1")
    return env


def execute_notebook(source: Path, output: Path, parameters: dict, *, timeout: float = 1800.0):
    """Execute one notebook with papermill in a kernel of this Python.

    Parameters
    ----------
    source, output : pathlib.Path
        Input notebook and where to write the executed copy.
    parameters : dict
        Values injected after the ``parameters`` cell.
    timeout : float
        Per-cell time limit [s].

    Returns
    -------
    nbformat.NotebookNode
        The executed notebook.

    Raises
    ------
    papermill.PapermillExecutionError
        If a cell raised (the executed copy, with the traceback, is still written).
    """
    import papermill as pm
    saved = dict(os.environ)
    os.environ.clear()
    os.environ.update(_kernel_env())
    try:
        return pm.execute_notebook(
            str(source), str(output), parameters=parameters, kernel_name="python3",
            cwd=str(Path(source).parent), progress_bar=False, execution_timeout=timeout,
            kernel_manager_class=current_env_kernel_manager())
    finally:
        os.environ.clear()
        os.environ.update(saved)
