"""``dlfkit voila``: the workbench notebooks served as apps for a class, nothing from outside.

Voilà renders each notebook as a page of its outputs and live widgets (no code). Its stock
"lab" template loads two Font Awesome style sheets from a CDN; dlfkit's template
(``dlfkit/app/voila/voila/templates/dlfkit``) is that template without them, found through
``JUPYTER_PATH``. So ``dlfkit voila`` is ``voila notebooks/ --template=dlfkit`` with that path
set; every other argument goes to Voilà unchanged.
"""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

__all__ = ["TEMPLATE", "template_root", "voila_env", "voila_command", "add_voila_parser"]

#: Name of dlfkit's Voilà template.
TEMPLATE = "dlfkit"


def template_root() -> Path:
    """The folder to put on ``JUPYTER_PATH`` so that Voilà finds :data:`TEMPLATE`."""
    return Path(__file__).resolve().parent / "voila"


def voila_env(env: dict | None = None) -> dict:
    """``env`` (default the process environment) with :func:`template_root` on JUPYTER_PATH.

    Parameters
    ----------
    env : dict, optional
        The environment to extend (not changed).
    """
    out = dict(os.environ if env is None else env)
    paths = [p for p in out.get("JUPYTER_PATH", "").split(os.pathsep) if p]
    root = str(template_root())
    if root not in paths:
        out["JUPYTER_PATH"] = os.pathsep.join([root, *paths])
    return out


def voila_command(target: str, extra=()) -> list[str]:
    """The Voilà command line for ``target`` (a notebook or a folder), dlfkit's template.

    Parameters
    ----------
    target : str
        Notebook or folder to serve.
    extra : sequence of str
        More Voilà arguments (``--port=8866``, ``--no-browser``, ...).
    """
    return [sys.executable, "-m", "voila", str(target), f"--template={TEMPLATE}", *extra]


def _run(args) -> int:
    from .report import notebook_dir
    target = args.target or str(notebook_dir())
    return subprocess.call(voila_command(target, args.voila_args), env=voila_env())


def add_voila_parser(subparsers):
    """Add the ``voila`` command (``dlfkit voila [TARGET] [VOILA ARGS...]``).

    Parameters
    ----------
    subparsers : argparse._SubParsersAction
        From ``parser.add_subparsers()``.

    Returns
    -------
    argparse.ArgumentParser
    """
    v = subparsers.add_parser(
        "voila", help="serve the notebooks with Voilà for a class (no request outside)",
        description="Voilà on the workbench notebooks (or TARGET) with dlfkit's template, "
                    "which loads nothing from outside the machine; other arguments go to Voilà.")
    v.add_argument("target", nargs="?", help="notebook or folder (default: dlfkit's notebooks/)")
    v.add_argument("voila_args", nargs="*", help="arguments for Voilà, after --")
    v.set_defaults(func=_run)
    return v
