"""The run command's progress bar: what it says, and its ETA from measured update times."""

from __future__ import annotations

from turnout_wear.cli.run_cmd import _eta, _progress_bar


def test_eta_uses_the_rate_of_the_updates_after_the_first():
    # the first update (10 s for 1 Mt) includes compilation and tables; later ones run 1 Mt in 20 s:
    # 10 - 3 = 7 Mt left at 0.05 Mt/s is 140 s
    marks = [(10.0, 1.0), (30.0, 2.0), (50.0, 3.0)]
    assert _eta(marks, 10.0, start=0.0) == "ETA 2:20"


def test_eta_of_the_first_update_alone_is_its_own_rate():
    assert _eta([(30.0, 0.5)], 3.0, start=0.0) == "ETA 2:30"
    assert _eta([(30.0, 0.0)], 3.0, start=0.0) == ""


def test_bar_shows_updates_status_and_eta_together(capsys):
    bar, update = _progress_bar(30.0, "wear")
    update(0.0, "building the turnout sections")
    assert "building the turnout sections" in bar.postfix
    update(1.0, 1)
    update(0.0, "passages 1 of 4 done")
    assert bar.postfix.startswith("1 updates, passages 1 of 4 done, ETA")
    update(2.0, 2)
    assert "passages" not in bar.postfix and bar.n == 2.0
    bar.close()
