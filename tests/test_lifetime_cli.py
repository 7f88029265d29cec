"""``dlfkit lifetime``: help, refusals naming the option, a short run kept in --out, resume."""

import pandas as pd
import pytest

from dlfkit.app.cli import main


def test_help_lists_the_options(capsys):
    assert main(["lifetime", "--help"]) == 0
    out = capsys.readouterr().out
    for opt in ("--years", "--traffic", "--bridge", "--workers", "--out", "--resume",
                "--section-modulus", "--dask", "--two-way"):
        assert opt in out


@pytest.mark.parametrize("argv, words", [
    (["--years", "0.01"], "--years must give at least 10 days"),
    (["--resume"], "--resume needs --out"),
    (["--section-modulus", "-1"], "--section-modulus must be > 0"),
    (["--response", "deflection", "--section-modulus", "0.03"], "needs --response moment"),
    (["--traffic", "no-such-file.csv"], "--traffic"),
    (["--workers", "2", "--dask", "tcp://127.0.0.1:1"], "exclude each other"),
])
def test_bad_options_are_refused_by_name(argv, words, capsys):
    assert main(["lifetime", "--quiet", *argv]) == 2
    assert words in capsys.readouterr().err


def test_a_short_run_is_kept_and_resumed(tmp_path, capsys):
    out = tmp_path / "life"
    argv = ["lifetime", "--years", "0.04", "--trucks-per-day", "60", "--bridge", "beam",
            "--top", "1", "--sample", "1", "--block-days", "5", "--section-modulus", "0.03",
            "--out", str(out), "--quiet", "--seed", "3"]
    assert main(argv) == 0
    text = capsys.readouterr().out
    assert "10 days" in text and "fatigue" in text
    summary = pd.read_csv(out / "summary.csv", index_col=0)
    assert {"static", "total", "adr", "lrfd_im"} <= set(summary.columns)
    assert len(pd.read_csv(out / "daily.csv")) == 10
    assert main(argv) == 2                            # already holds a run
    assert "already holds a run" in capsys.readouterr().err
    assert main(argv + ["--resume"]) == 0            # complete: loaded, the same summary
    again = pd.read_csv(out / "summary.csv", index_col=0)
    pd.testing.assert_frame_equal(summary, again)


def test_two_way_traffic_runs_with_dynamics(tmp_path, capsys):
    """--two-way: lane 1 carries traffic from the right end, simulated with dynamics."""
    from dlfkit.app.lifetime_cli import _traffic
    import argparse
    args = argparse.Namespace(traffic="paper", headway="free-flow", lanes=4, two_way=True,
                              trucks_per_day=10.0, seed=1)
    assert [ln.direction for ln in _traffic(args, ValueError).lane_settings] == [1, 1, -1, -1]
    out = tmp_path / "two"
    argv = ["lifetime", "--years", "0.04", "--trucks-per-day", "60", "--bridge", "beam",
            "--top", "1", "--sample", "1", "--block-days", "10", "--two-way", "--out", str(out),
            "--quiet", "--seed", "4"]
    assert main(argv) == 0
    daily = pd.read_csv(out / "daily.csv")
    total = [c for c in daily.columns if c.startswith("total_")]
    assert len(daily) == 10 and total and daily[total].notna().all().all()


def test_the_lifetime_bench_prints_the_year_on_both_executors(monkeypatch):
    """dlfkit bench --lifetime's lines: the year on the machine's processes against the
    target, the same on Dask, the Dask scaling to 75 years (the timings faked: never timed
    in a test)."""
    from dlfkit.app import bench_lifetime as B
    fake = {"year_seconds": 50.0, "dask_year_seconds": 70.0, "days": 250, "trucks": 10,
            "events": 9, "dynamic": 3, "workers": 2, "scaling": {1: 0.5, 2: 0.3}}
    monkeypatch.setattr(B, "lifetime_times", lambda days, scaling_days: fake)
    lines = []
    B.run_lifetime_bench(250, 50, print_fn=lines.append)
    text = "\n".join(lines)
    assert "on 2 processes (dlfkit lifetime --workers 2): 50.0 s" in text
    assert "target <= 60 s: met" in text
    assert "the same on 2 Dask worker(s): 70.0 s" in text
    assert "75 years 94 min" in text and "speed-up 2 against 1 worker(s): 1.67x" in text
