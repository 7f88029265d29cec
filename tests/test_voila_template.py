"""Voilà for a class (issue #20): ``dlfkit voila`` is the offline way in, and the README's
fallback ``JUPYTER_PATH=dlfkit/app/voila voila notebooks/ --template=dlfkit`` finds the same
template. No server is started."""

import os
from pathlib import Path

import pytest

from dlfkit.app import classroom

ROOT = Path(__file__).resolve().parents[1]


def test_readme_fallback_path_finds_dlfkits_template(monkeypatch):
    paths = pytest.importorskip("voila.paths")
    monkeypatch.chdir(ROOT)
    monkeypatch.setenv("JUPYTER_PATH", os.path.join("dlfkit", "app", "voila"))
    found = paths.collect_template_paths(["voila", "nbconvert"], classroom.TEMPLATE, prune=True)
    assert Path(found[0]).resolve() == classroom.template_root() / "voila" / "templates" / "dlfkit"
    readme = (ROOT / "README.md").read_text()
    assert "JUPYTER_PATH=dlfkit/app/voila voila notebooks/ --template=dlfkit" in readme
    assert "**`dlfkit voila` is the offline way in**" in readme


def test_dlfkit_voila_uses_the_template_without_cdn_links():
    cmd = classroom.voila_command("notebooks")
    assert f"--template={classroom.TEMPLATE}" in cmd
    env = classroom.voila_env({"JUPYTER_PATH": "/x"})
    assert env["JUPYTER_PATH"].split(os.pathsep)[0] == str(classroom.template_root())
    template = (classroom.template_root() / "voila" / "templates" / "dlfkit" /
                "index.html.j2").read_text()
    assert "fontawesome" in template and "replace(" in template     # the two links removed
