"""Where the workbench notebooks are and which of them a report runs."""

from __future__ import annotations

from pathlib import Path

__all__ = ["notebook_dir", "find_notebooks"]


def notebook_dir() -> Path:
    """The workbench's ``notebooks/`` folder (beside the package in a checkout or a wheel)."""
    here = Path(__file__).resolve().parents[2]        # the dlfkit package
    for candidate in (here / "notebooks", here.parent / "notebooks"):
        if candidate.is_dir() and any(candidate.glob("[0-9][0-9]_*.ipynb")):
            return candidate
    raise ValueError(f"the workbench notebooks were not found beside {here}; "
                     "give their folder with --source DIR")


def find_notebooks(source: Path, only=None) -> list[Path]:
    """The numbered notebooks ``NN_name.ipynb`` in ``source``, in order, optionally filtered.

    Parameters
    ----------
    source : pathlib.Path
        Folder to search.
    only : sequence of str, optional
        Names or number prefixes to keep (``"04"``, ``"04_dynamic_load_factor"``).
    """
    books = sorted(p for p in Path(source).glob("[0-9][0-9]_*.ipynb"))
    if not books:
        raise ValueError(f"no notebooks named NN_*.ipynb in {source}")
    if only:
        keep = []
        for key in only:
            match = [b for b in books if b.stem == key or b.stem.split("_")[0] == key
                     or b.name == key]
            if not match:
                raise ValueError(f"--notebooks {key!r} matches none of "
                                 f"{[b.stem for b in books]}")
            keep += [m for m in match if m not in keep]
        books = sorted(keep)
    return books
