"""Captions for the workbench pages: what to notice in a figure, and sentences from results.

A figure's caption on a page is a Markdown cell right after the figure's cell that begins with
:data:`NOTICE` (``*What to notice:*``). When the sentence depends on the run (a fraction
of crossings, a frequency), the figure's cell ends with :func:`notice`, which shows the same
caption from code. :func:`tandem_lift_off` writes the caption of a tandem-arrangement study
(why walking beams lift a wheel), :func:`calibration_verdict` the verdict of a calibration in
words, and :func:`is_caption` tells a caption cell from any other (the notebook tests).
:func:`result` states a computed result as a sentence in the page's type (instead of a
``print``, which a page shows as monospace program output). Maths between single dollars in
a caption or a result is typeset (:mod:`dlfkit.ui.maths`).
"""

from __future__ import annotations

import html

from ..calibration.result import calibration_verdict  # noqa: F401 - a caption too
from .maths import RAW_MATH, math_html, math_text, raw_math  # noqa: F401 - captions' maths
from .tables import LIFT_OFF_DECIMALS, percent

__all__ = ["NOTICE", "notice", "notice_html", "result", "result_html", "math_html", "math_text", "is_caption",
           "tandem_lift_off", "calibration_verdict", "RAW_MATH", "raw_math"]

#: How a caption begins (Markdown): the same words in a Markdown cell and from :func:`notice`.
NOTICE = "*What to notice:*"


def notice_html(text: str) -> str:
    """The HTML of a caption: ``<p class="dlf-caption"><em>What to notice:</em> text</p>``.

    Parameters
    ----------
    text : str
        The sentence(s) after "What to notice:" (plain text, escaped; maths between single
        dollars typeset, :func:`math_html`).
    """
    return f'<p class="dlf-caption"><em>What to notice:</em> {math_html(text)}</p>'


def notice(text: str):
    """A caption shown from code (the last expression of a figure's cell).

    Parameters
    ----------
    text : str
        What to notice, in sentences computed from the run.

    Returns
    -------
    IPython.display.HTML
        Renders as :func:`notice_html` (plain text: the same words).
    """
    from IPython.display import HTML

    class _Caption(HTML):
        def __repr__(self):
            return f"What to notice: {math_text(text)}"
    return _Caption(notice_html(text))


def result_html(text: str) -> str:
    """The HTML of a result sentence: ``<p class="dlf-result">text</p>`` (maths typeset).

    Parameters
    ----------
    text : str
        The sentence(s) (plain text, escaped; maths between single dollars typeset).
    """
    return f'<p class="dlf-result">{math_html(text)}</p>'


def result(text: str):
    """A sentence of the run's result for the page, in the page's type (not a ``print``).

    ``print`` puts its text on a page as a monospace block of program output; a teacher's
    handout reads as prose, so the notebooks state a computed result with this instead
    (issue #26: "program output in monospace").

    Parameters
    ----------
    text : str
        The sentence(s), computed from the run; maths between single dollars.

    Returns
    -------
    IPython.display.HTML
        Renders as :func:`result_html`; its text repr is the sentence.
    """
    from IPython.display import HTML

    class _Result(HTML):
        def __repr__(self):
            return math_text(text)
    return _Result(result_html(text))


def is_caption(markdown: str) -> bool:
    """True when a Markdown cell's source is a figure caption (begins with :data:`NOTICE`).

    Parameters
    ----------
    markdown : str
        The cell's source.
    """
    return markdown.lstrip().startswith(NOTICE)


def tandem_lift_off(study, pitch_hz=None, truck: str = "") -> str:
    """What to notice in a study of the tandem arrangements: who lifts a wheel, and why.

    Parameters
    ----------
    study : pandas.DataFrame
        ``scenario.sweep(base, "tandems", [...], n)``: a ``value`` (``"lumped"``,
        ``"walking_beam"``, ``"independent"``) and ``lift_off_fraction`` [-] per row, and the
        ``mean`` DLF.
    pitch_hz : float or sequence of float, optional
        The walking beams' rocking (tandem pitch) frequencies [Hz] (``ω² = Σ k_t e_j² / I``).
    truck : str
        The truck's name, for the sentence.

    Returns
    -------
    str
        Sentences for :func:`notice`: the share of crossings with a lift-off per arrangement
        and, when walking beams lift a wheel in most crossings, the reason (docs/model.md §2.7,
        docs/calibration.md §9).
    """
    share = {str(v): float(f) for v, f in zip(study["value"], study["lift_off_fraction"])}
    mean = {str(v): float(m) for v, m in zip(study["value"], study["mean"])}
    names = {"lumped": "lumped tandems", "walking_beam": "walking beams",
             "independent": "independent axles"}
    # the percentages from the digits the study's table shows (tables.sweep): 0.975 is 0.97
    # there, so 97 % here, not the 98 % of f"{0.975:.0%}" (issue #26)
    parts = [f"{names.get(k, k.replace('_', ' '))} {percent(f, LIFT_OFF_DECIMALS)}"
             for k, f in share.items()]
    who = f"the {truck}" if truck else "the truck"
    text = f"Crossings in which a wheel of {who} leaves the deck: " + ", ".join(parts) + "."
    beam = share.get("walking_beam")
    if beam is not None and beam > 0.5:
        freq = ""
        if pitch_hz is not None:
            f = [float(p) for p in (pitch_hz if hasattr(pitch_hz, "__len__") else [pitch_hz])]
            if f:
                freq = (f" at about {min(f):.0f} Hz" if max(f) - min(f) < 0.5 else
                        f" at {min(f):.0f}–{max(f):.0f} Hz")
        text += (f" Walking beams lift a wheel in most crossings because the beam is light (its "
                 f"axles' unsprung mass only) and rocks on its stiff tires{freq} with nothing but "
                 "its own inertia: a bump under one axle unloads the other until its wheel "
                 "leaves the deck (docs/model.md §2.7, docs/calibration.md §9).")
        if "lumped" in mean:
            change = f"{mean['walking_beam'] - mean['lumped']:+.3f}".replace("-", "−")
            text += f" With walking beams the mean DLF moves by {change} against lumped tandems."
    return text
