"""dlfkit.ui.captions: what to notice, in words computed from a run (issue #20)."""

import pandas as pd

from dlfkit.ui import captions as C


def test_notice_shows_the_caption_in_html_and_text():
    c = C.notice("the <peak> moves")
    assert c.data == '<p class="dlf-caption"><em>What to notice:</em> the &lt;peak&gt; moves</p>'
    assert repr(c) == "What to notice: the <peak> moves"
    assert C.is_caption("*What to notice:* the curves meet") and not C.is_caption("# Title")


def test_tandem_lift_off_explains_the_walking_beams_hop():
    study = pd.DataFrame({"value": ["lumped", "walking_beam", "independent"],
                          "lift_off_fraction": [0.0, 0.975, 0.05], "mean": [1.18, 1.13, 1.12]})
    text = C.tandem_lift_off(study, [8.85, 11.42], "T5")
    # the table (two decimals) shows 0.975 as 0.97: the caption says 97 % (issue #26 item 14)
    assert "lumped tandems 0 %, walking beams 97 %, independent axles 5 %" in text
    assert "Walking beams lift a wheel in most crossings" in text
    assert "at 9–11 Hz" in text and "light" in text and "unloads the other" in text
    assert "moves by −0.050 against lumped" in text
    calm = study.assign(lift_off_fraction=[0.0, 0.2, 0.0])
    assert "most crossings" not in C.tandem_lift_off(calm)       # no hop: no explanation
    assert "at about 9 Hz" in C.tandem_lift_off(study, 8.85)
