"""``dlfkit lifetime``: a bridge's traffic over years, its characteristic effects, ADR, fatigue.

The options are the engineer's: years of traffic, trucks per day per lane, the bridge (the
paper's beam or its five girders), the road, the workers; the run is kept in ``--out`` and
finished with ``--resume`` after an interruption.
"""

from __future__ import annotations

import argparse
from contextlib import ExitStack
from pathlib import Path

__all__ = ["add_lifetime_parser", "run_lifetime"]

_BRIDGES = ("beam", "grillage")
_RESPONSES = ("moment", "deflection")


def _traffic(args, option_error):
    from dlfkit import lifetime
    spec = args.traffic
    if spec == "paper" or spec.lower().startswith("grave:"):
        headway = args.headway
        if spec.lower().startswith("grave:") and not headway.startswith("btls-"):
            headway = "btls-freeflow"
        # --two-way: the first lanes one way, the last half the other (a two-lane road: one
        # lane each way; PyBTLS numbers the +1 lanes first)
        back = args.lanes // 2 if args.two_way else 0
        return lifetime.TrafficStream(lanes=args.lanes, trucks_per_day=args.trucks_per_day,
                                      mix=spec, headway=headway, seed=args.seed,
                                      direction=[1] * (args.lanes - back) + [-1] * back)
    path = Path(spec)
    if not path.is_file():
        raise option_error(f"--traffic: {spec!r} is neither 'paper', 'grave:<site>' nor a file")
    fmt = args.format or ("csv" if path.suffix.lower() == ".csv" else "btls")
    return lifetime.read_traffic(path, format=fmt)


def _bridge(args):
    import dlfkit
    from dlfkit.bridges import Grillage
    from dlfkit.responses import Deflection, Moment
    kind = Moment if args.response == "moment" else Deflection
    if args.bridge == "beam":
        b = dlfkit.Bridge.paper_example()
        return b, (kind(0.5 * b.length),)
    g = Grillage.paper_example(n_girders=args.girders)
    return g, g.girder_responses(kind(0.5 * g.length))


def run_lifetime(args, option_error) -> int:
    """Run ``dlfkit lifetime``; print the summary; return the exit status.

    Parameters
    ----------
    args : argparse.Namespace
        The parsed options.
    option_error : type
        The exception a bad option raises.
    """
    from dlfkit import lifetime
    from dlfkit.lifetime.schema import DAYS_PER_YEAR
    if args.resume and not args.out:
        raise option_error("--resume needs --out (the folder of the run to finish)")
    from dlfkit.lifetime.extremes import MIN_MAXIMA
    if args.years * DAYS_PER_YEAR < MIN_MAXIMA - 0.5:
        raise option_error(f"--years must give at least {MIN_MAXIMA} days for a fit "
                           f"(>= {MIN_MAXIMA / DAYS_PER_YEAR:g}), got {args.years:g}")
    if args.section_modulus is not None and args.section_modulus <= 0:
        raise option_error(f"--section-modulus must be > 0 m^3, got {args.section_modulus:g}")
    if args.section_modulus is not None and args.response != "moment":
        raise option_error("--section-modulus needs --response moment (stress = M / S)")
    traffic = _traffic(args, option_error)
    bridge, responses = _bridge(args)
    days = max(1, round(args.years * DAYS_PER_YEAR))
    road = None if args.road == "smooth" else args.road
    kw = {} if not hasattr(traffic, "lane_settings") else {"days": days}
    with ExitStack() as stack:
        from dlfkit.app.cli import _make_executor
        executor = _make_executor(args.workers, args.dask, stack, option_error)
        res = lifetime.lifetime_load_effects(
            traffic, bridge, responses, dynamic=None if args.static else "governing",
            seed=args.seed, executor=executor, out=args.out, resume=args.resume,
            progress=not args.quiet, road=road, top=args.top, sample=args.sample,
            block_days=args.block_days, **kw)
    summary = res.summary(args.return_period)
    print(f"{res.n_days:,} days ({res.years:.3g} years), "
          f"{int(res.daily['vehicles'].sum()):,} trucks, "
          f"{int(res.daily['events'].sum()):,} events; {args.return_period:g}-year return "
          "levels per response:")
    print(summary.to_string(float_format=lambda v: f"{v:.4g}"))
    if args.section_modulus is not None and not args.static:
        fat = res.fatigue(section_modulus=args.section_modulus, detail=args.detail)
        print("\nfatigue (sampled events):")
        print(fat.summary().to_string(float_format=lambda v: f"{v:.4g}"))
    if args.out:
        summary.to_csv(Path(args.out) / "summary.csv")
        res.to_frame().to_csv(Path(args.out) / "daily.csv")
        print(f"written {Path(args.out) / 'summary.csv'} and daily.csv")
    return 0


def _float(text):
    try:
        return float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not a number: {text!r}") from None


def add_lifetime_parser(sub) -> None:
    """Add ``dlfkit lifetime`` to the sub-command parsers.

    Parameters
    ----------
    sub : argparse._SubParsersAction
        The ``dlfkit`` command's sub-parsers.
    """
    from dlfkit.app.cli import _positive_int, _whole
    p = sub.add_parser(
        "lifetime", help="a bridge's traffic over years: characteristic effects, ADR, fatigue",
        description="Traffic over a bridge for --years (250 days a year): every event's static "
                    "effect, the dynamics of the events that govern, GEV return levels of the "
                    "daily maxima, the assessment dynamic ratio (characteristic total / static) "
                    "beside the codes, and fatigue with --section-modulus.")
    p.add_argument("--years", type=_float, default=1.0,
                   help="years of traffic (250 days each) (default 1)")
    p.add_argument("--traffic", default="paper",
                   help="'paper' (the paper's mix, default), 'grave:<site>' (PyBTLS's Grave "
                        "model, e.g. grave:auxerre; needs dlfkit[traffic]) or a traffic file "
                        "(CSV, or a PyBTLS vehicle file)")
    p.add_argument("--format", choices=("csv", "btls"), default=None,
                   help="format of a --traffic file (default by suffix: .csv is csv)")
    p.add_argument("--lanes", type=_positive_int, default=2,
                   help="lanes of the generated traffic, direction +1 (default 2)")
    p.add_argument("--two-way", action="store_true",
                   help="the last half of the lanes carry traffic the other way (direction "
                        "-1, from the right end): with --lanes 2, one lane each way")
    p.add_argument("--trucks-per-day", type=_float, default=2000.0,
                   help="trucks per day per lane (default 2000)")
    p.add_argument("--headway", default="free-flow",
                   choices=("free-flow", "congested", "constant", "btls-freeflow",
                            "btls-congested", "btls-heds", "btls-constant"),
                   help="headway model (default free-flow)")
    p.add_argument("--bridge", choices=_BRIDGES, default="grillage",
                   help="the paper's 100-ft bridge as one beam or as girders (default grillage)")
    p.add_argument("--girders", type=_positive_int, default=5,
                   help="girders of the grillage (default 5)")
    p.add_argument("--response", choices=_RESPONSES, default="moment",
                   help="mid-span moment or deflection of every girder (default moment)")
    p.add_argument("--road", default="paper",
                   help="'paper' (Table 4's mean spectrum, default), an ISO 8608 class A-H, "
                        "or 'smooth'")
    p.add_argument("--static", action="store_true", help="static effects only (no dynamics)")
    p.add_argument("--top", type=_positive_int, default=4,
                   help="events simulated per day and response: the largest static (default 4)")
    p.add_argument("--sample", type=_whole, default=4,
                   help="random events simulated per day for fatigue (default 4)")
    p.add_argument("--block-days", type=_positive_int, default=25,
                   help="days per task (default 25)")
    p.add_argument("--return-period", type=_float, default=75.0,
                   help="return period of the summary [years] (default 75, AASHTO LRFD)")
    p.add_argument("--section-modulus", type=_float, default=None,
                   help="girder section modulus [m^3] for fatigue (with --response moment)")
    p.add_argument("--detail", default="C",
                   help="fatigue detail: AASHTO category A..E' or an EN 1993-1-9 class "
                        "(default C)")
    p.add_argument("--workers", type=_positive_int, default=1,
                   help="processes (spawn) to run blocks on (default 1: this process)")
    p.add_argument("--dask", default=None, metavar="ADDRESS",
                   help="run blocks on a Dask scheduler at ADDRESS instead")
    p.add_argument("--seed", type=_whole, default=0, help="root seed (default 0)")
    p.add_argument("--out", default=None, metavar="FOLDER",
                   help="keep every finished block in FOLDER (and summary.csv, daily.csv)")
    p.add_argument("--resume", action="store_true", help="finish the run kept in --out")
    p.add_argument("--quiet", action="store_true", help="no progress bar")

    def _run(args):
        from dlfkit.app.cli import _OptionError
        return run_lifetime(args, _OptionError)

    p.set_defaults(func=_run)
