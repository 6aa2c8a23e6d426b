"""rttf.score and rttf.calibrate against the CLI; a fire algorithm in Python."""

from __future__ import annotations

import json

import pytest

import rttf
from conftest import cli, cli_json
from window_algorithm import PyWindow

WINDOW = "window:window=0.01,threshold=1.2"
PERTURB = "gain=0.9..1.1,noise=0.5g,seeds=2"


@pytest.fixture(scope="module")
def standard(tmp_path_factory):
    """The standard matrix (`rttf-sim matrix`), written by the CLI."""
    d = tmp_path_factory.mktemp("matrix")
    cli("matrix", "-o", str(d / "standard"))
    return d / "standard" / "matrix.csv"


def cli_score(matrix, *flags):
    lines = cli_json("score", str(matrix), "--format", "json", *flags, cwd=matrix.parent.parent, ok_codes=(0, 1))
    return lines[:-1], lines[-1]["summary"]


@pytest.mark.parametrize("perturb", [None, PERTURB])
def test_builtin_score_equals_the_cli(standard, perturb, monkeypatch):
    monkeypatch.chdir(standard.parent.parent)
    flags = ["--algorithm", WINDOW] + (["--perturb", perturb] if perturb else [])
    events, summary = cli_score(standard, *flags)
    card = rttf.score(standard, algorithm=WINDOW, perturb=perturb)
    assert card.events == events
    assert card.summary == summary
    assert card.summary["events"] == len(events) > 10


@pytest.mark.parametrize("perturb", [None, PERTURB])
def test_a_python_window_scores_exactly_as_the_builtin(standard, perturb):
    builtin = rttf.score(standard, algorithm=WINDOW, perturb=perturb)
    python = rttf.score(standard, algorithm=PyWindow(0.01, 1.2), perturb=perturb)
    for a, b in zip(builtin.events, python.events):
        assert (a["file"], a["verdict"], a["fire_s"], a["nominal_fire_s"], a["worst_case"]) == (
            b["file"], b["verdict"], b["fire_s"], b["nominal_fire_s"], b["worst_case"]
        )
    assert len(builtin.events) == len(python.events)
    # Everything but the source's name is the same.
    s_b, s_p = dict(builtin.summary), dict(python.summary)
    assert s_p.pop("source") == "Python algorithm PyWindow"
    s_b.pop("source")
    assert s_b == s_p
    # The algorithm fired somewhere, and held off somewhere.
    fired = [e["nominal_fire_s"] is not None for e in python.events]
    assert any(fired) and not all(fired)


def test_python_algorithm_is_latched_and_reset_per_event(standard):
    class Counter:
        def __init__(self):
            self.resets = 0
            self.calls_after_fire = 0
            self.fired = False

        def reset(self):
            self.resets += 1
            self.fired = False

        def decide(self, inp):
            if self.fired:
                self.calls_after_fire += 1
            assert isinstance(inp.step, int) and inp.t == pytest.approx(inp.step * inp.period, rel=1e-6)
            self.fired = inp.dv > 2.0
            return self.fired

    c = Counter()
    card = rttf.score(standard, algorithm=c)
    assert c.resets >= card.summary["events"]
    # Once fired, the sensor does not consult the algorithm again in that event.
    assert c.calls_after_fire == 0


def test_python_algorithm_errors_are_raised(standard):
    class Broken:
        def reset(self):
            pass

        def decide(self, inp):
            raise ZeroDivisionError("boom")

    with pytest.raises(ZeroDivisionError, match="boom"):
        rttf.score(standard, algorithm=Broken())
    with pytest.raises(rttf.ConfigError, match="reset"):
        rttf.score(standard, algorithm=object())
    with pytest.raises(rttf.ConfigError, match="algorithm"):
        rttf.score(standard, algorithm="no-such-algorithm")


def test_calibrate_equals_the_cli(standard, monkeypatch):
    monkeypatch.chdir(standard.parent.parent)
    lines = cli_json(
        "calibrate", str(standard), "--algorithm", "window", "--format", "json",
        cwd=standard.parent.parent, ok_codes=(0, 1),
    )
    c = rttf.calibrate(standard, algorithm="window")
    assert lines[0]["calibration"] == {"algorithm": c.algorithm, "settings": c.settings, "runs": c.runs}
    assert c.scorecard.events == lines[1:-1]
    assert c.scorecard.summary == lines[-1]["summary"]
    assert c.name == "window" and set(c.params) == {"window", "threshold"}
    # The chosen parameters score the same when given back.
    again = rttf.score(standard, algorithm=c.algorithm)
    assert [e["verdict"] for e in again.events] == [e["verdict"] for e in c.scorecard.events]


def test_to_pandas(standard):
    pd = pytest.importorskip("pandas")
    card = rttf.score(standard, algorithm="combined")
    df = card.to_pandas()
    assert isinstance(df, pd.DataFrame)
    assert len(df) == card.summary["events"]
    assert list(df["verdict"]) == [e["verdict"] for e in card.events]


def test_matrix_errors_are_input_errors(tmp_path):
    m = tmp_path / "m.csv"
    m.write_text("file,mode,impact_speed_mps,class\nnope.csv,frontal,15,must\n")
    with pytest.raises(rttf.InputError) as info:
        rttf.score(m, algorithm="combined")
    assert info.value.path == str(m)
    assert info.value.line == 2
