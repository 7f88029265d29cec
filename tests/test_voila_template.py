"""Voilà for a class (issue #20): plain ``voila notebooks/`` in the repository's root and
``dlfkit voila`` both use dlfkit's CDN-free template, and the README's fallback
``JUPYTER_PATH=dlfkit/app/voila voila notebooks/ --template=dlfkit`` finds the same template.
No server is started (tests/test_browser_live.py serves them in a browser)."""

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
    assert "`voila notebooks/`, typed in the repository's root" in readme


def test_dlfkit_voila_uses_the_template_without_cdn_links():
    cmd = classroom.voila_command("notebooks")
    assert f"--template={classroom.TEMPLATE}" in cmd
    env = classroom.voila_env({"JUPYTER_PATH": "/x"})
    assert env["JUPYTER_PATH"].split(os.pathsep)[0] == str(classroom.template_root())
    template = (classroom.template_root() / "voila" / "templates" / "dlfkit" /
                "index.html.j2").read_text()
    assert "fontawesome" in template and "replace(" in template     # the two links removed


_PLAIN_VOILA = """
import json, os
os.environ.pop("JUPYTER_PATH", None)
from voila.app import Voila
app = Voila()
app.initialize(["notebooks/00_index.ipynb", "--no-browser"])
print(json.dumps({"template": app.voila_configuration.template,
                  "paths": [str(p) for p in app.template_paths]}))
"""


def test_plain_voila_in_the_root_uses_dlfkits_template():
    """``voila notebooks/`` typed in the repository's root, no option: the root's voila.json
    names dlfkit's template and the installed environment holds it (pyproject's shared-data),
    the same file as the package's. No server is started (``Voila.initialize`` only)."""
    import json
    import subprocess
    import sys
    pytest.importorskip("voila.app")
    env = {k: v for k, v in os.environ.items() if k != "JUPYTER_PATH"}
    done = subprocess.run([sys.executable, "-c", _PLAIN_VOILA], cwd=ROOT, env=env,
                          capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stderr
    got = json.loads(done.stdout.strip().splitlines()[-1])
    assert got["template"] == classroom.TEMPLATE
    first = Path(got["paths"][0])
    assert first.parts[-3:] == ("voila", "templates", classroom.TEMPLATE), got["paths"][:3]
    assert first.resolve() != (classroom.template_root() / "voila" / "templates" /
                               classroom.TEMPLATE).resolve()    # the installed copy
    ours = classroom.template_root() / "voila" / "templates" / classroom.TEMPLATE
    for f in ours.iterdir():
        assert (first / f.name).read_text() == f.read_text(), \
            f"{first / f.name} differs from {f}: reinstall (pip install -e .)"
