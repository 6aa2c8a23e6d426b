"""The occupant: `occupant=` of evaluate, batch, score, calibrate and report
against the CLI's `--occupant`; the belted occupant streamed by
rttf.Evaluator against evaluate; rttf.identify_occupant against `rttf-sim
occupant`; the ConfigError texts of bad specifications."""

from __future__ import annotations

import json
import math
import subprocess

import numpy as np
import pytest

import rttf
from conftest import EXAMPLE_FILES, EXAMPLES, REPO, SHARED, cli, cli_json, recorded, rttf_sim
from test_report import cli_page, command_of, without_command
from test_stream import evaluator_like_evaluate

BELTED = "belted:slack=5mm,frequency=8Hz"
CAMRY = "nhtsa-10146-camry-2018-ncap/v10146.EV5"
BELTED_KEYS = {"t_belted_s", "rttf_belted_s", "rttf_belted_known_step", "margin_belted_s", "contact_velocity_mps"}


@pytest.mark.parametrize("rel", EXAMPLE_FILES)
@pytest.mark.parametrize(
    "opts,flags",
    [
        ({"occupant": BELTED}, ["--occupant", BELTED]),
        (
            {"occupant": "belted:slack=0.5in,frequency=12Hz,damping=0.3", "fire_at": 0.01, "clearances": (0.1, 0.2)},
            ["--occupant", "belted:slack=0.5in,frequency=12Hz,damping=0.3", "--fire-at", "10ms"]
            + ["--clearance", "100mm", "--clearance", "200mm"],
        ),
    ],
)
def test_belted_to_dict_equals_the_cli_json_on_every_example(rel, opts, flags, monkeypatch):
    monkeypatch.chdir(REPO)
    ev = rttf.evaluate(rttf.read(rel), **opts)
    (line,) = cli_json("evaluate", "--format", "json", *flags, rel)
    assert ev.to_dict() == line
    # The belted keys are there, per clearance and the occupant object.
    assert set(line["clearances"][0]) >= BELTED_KEYS and line["occupant"]["model"] == "belted"


def test_dummy_driver_on_the_camry_equals_the_cli_and_the_identification():
    path = recorded(CAMRY)
    ev = rttf.evaluate(rttf.read(path), occupant="dummy:driver")
    (line,) = cli_json("evaluate", "--format", "json", "--occupant", "dummy:driver", str(path))
    assert ev.to_dict() == line
    assert ev.occupant.model == "dummy:driver:chest"
    # The restraint is rttf-sim occupant's fit (f32 in the core).
    (fit,) = cli_json("occupant", str(path), "--format", "json")
    assert ev.occupant.frequency_hz == pytest.approx(fit["frequency_hz"], rel=1e-6)
    assert ev.occupant.slack_m == pytest.approx(fit["slack_m"], abs=1e-9)
    # The model's crossing of 127 mm as the identification streams it.
    assert ev.clearances[0].t_belted_s == pytest.approx(fit["clearances"][0]["t_model_s"], abs=1e-6)


def test_belted_attributes_and_none_when_unbelted():
    p = rttf.read(EXAMPLES / "kelvin_35mph_c600mm_tm75ms.csv")
    ev = rttf.evaluate(p, occupant=BELTED, fire_at=0.005)
    d = ev.to_dict()
    c = ev.clearances[0]
    assert c.rttf_belted_s == d["clearances"][0]["rttf_belted_s"]
    assert c.t_belted_s - c.rttf_belted_s == pytest.approx(0.030, abs=1e-7)
    assert c.margin_belted_s == pytest.approx(c.rttf_belted_s - 0.005, abs=1e-6)
    assert c.rttf_belted_known_step == d["clearances"][0]["rttf_belted_known_step"]
    assert ev.occupant.frequency_hz == 8.0 and ev.occupant.slack_m == 0.005 and ev.occupant.damping == 0.0
    assert ev.occupant.to_dict() == d["occupant"]
    # The belt holds the occupant back: later than free flight.
    assert c.t_belted_s > c.t_clearance_s
    free = rttf.evaluate(p, fire_at=0.005)
    assert "occupant" not in free.to_dict() and not BELTED_KEYS & set(free.to_dict()["clearances"][0])
    assert free.occupant is None
    for k in BELTED_KEYS:
        assert getattr(free.clearances[0], k) is None, k
    # Free flight's figures are the same with and without the belt.
    for k in ("t_clearance_s", "rttf_s", "margin_s", "v_contact_mps"):
        assert getattr(free.clearances[0], k) == getattr(c, k), k
    with pytest.raises(AttributeError, match="no field"):
        free.clearances[0].no_such_field
    assert "rttf_belted_s" in dir(free.clearances[0])
    assert rttf.evaluate(p, occupant="unbelted", fire_at=0.005).to_dict() == free.to_dict()


def belted_square_wave(a, slack, omega, c):
    """The undamped belted occupant under a constant deceleration `a`
    (docs/method.md 5.1), in closed form: free flight `a t^2 / 2` until the
    slack is taken up at `t_s`, then `y = (a/w^2)(1 - cos w tau) + (v_s/w)
    sin w tau` past it. Returns (t_s, time the travel reaches `c`, the
    velocity then), by bisection up to the first maximum."""
    t_s = math.sqrt(2 * slack / a)
    v_s = a * t_s

    def y(tau):
        return a / omega**2 * (1 - math.cos(omega * tau)) + v_s / omega * math.sin(omega * tau)

    lo, hi = 0.0, (math.pi - math.atan(v_s * omega / a)) / omega
    assert y(hi) > c - slack
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if y(mid) < c - slack else (lo, mid)
    tau = 0.5 * (lo + hi)
    v = a / omega * math.sin(omega * tau) + v_s * math.cos(omega * tau)
    return t_s, t_s + tau, v


def test_belted_requirement_of_a_square_wave_is_the_closed_form():
    a = 20 * 9.80665
    t = np.arange(2000) * 1e-4
    p = rttf.Pulse.from_arrays(t, np.full(t.size, -20.0), v0=45.0)
    ev = rttf.evaluate(p, occupant=BELTED)
    t_s, t_c, v_c = belted_square_wave(a, 0.005, 2 * math.pi * 8.0, 0.127)
    assert ev.occupant.t_contact_s == pytest.approx(t_s, abs=2e-6)
    assert ev.clearances[0].t_belted_s == pytest.approx(t_c, abs=2e-6)
    assert ev.clearances[0].rttf_belted_s == pytest.approx(t_c - 0.030, abs=2e-6)
    assert ev.clearances[0].contact_velocity_mps == pytest.approx(v_c, rel=1e-4)
    # Free flight beside it: sqrt(2 c / a).
    assert ev.clearances[0].t_clearance_s == pytest.approx(math.sqrt(2 * 0.127 / a), abs=2e-6)


def test_batch_takes_the_occupant(monkeypatch, tmp_path):
    monkeypatch.chdir(REPO)
    files = [f for f in EXAMPLE_FILES if f.endswith(".csv")]
    got = rttf.batch(files, occupant=BELTED)
    out = tmp_path / "summary.json"
    cli("batch", "--occupant", BELTED, "--out", str(out), *files)
    rows = json.loads(out.read_text())
    assert len(rows) == len(files) and [e.to_dict() for e in got] == rows
    assert all(e.occupant.model == "belted" for e in got)


def test_score_and_calibrate_take_the_occupant(tmp_path, monkeypatch):
    cli("matrix", "-o", str(tmp_path / "standard"))
    matrix = tmp_path / "standard" / "matrix.csv"
    monkeypatch.chdir(tmp_path)
    window = "window:window=0.01,threshold=1.2"
    lines = cli_json(
        "score", str(matrix), "--format", "json", "--algorithm", window, "--occupant", BELTED,
        cwd=tmp_path, ok_codes=(0, 1),
    )
    card = rttf.score(matrix, algorithm=window, occupant=BELTED)
    assert card.events == lines[:-1] and card.summary == lines[-1]["summary"]
    # The belted requirement is later than free flight's: the RTTFs differ.
    free = rttf.score(matrix, algorithm=window)
    assert [e["rttf_s"] for e in free.events] != [e["rttf_s"] for e in card.events]
    lines = cli_json(
        "calibrate", str(matrix), "--format", "json", "--algorithm", "window", "--occupant", BELTED,
        cwd=tmp_path, ok_codes=(0, 1),
    )
    cal = rttf.calibrate(matrix, algorithm="window", occupant=BELTED)
    assert lines[0]["calibration"] == {"algorithm": cal.algorithm, "settings": cal.settings, "runs": cal.runs}
    assert cal.scorecard.events == lines[1:-1] and cal.scorecard.summary == lines[-1]["summary"]


def test_report_takes_the_occupant(tmp_path, monkeypatch):
    files = ["examples/pulses/kelvin_35mph_c600mm_tm75ms.csv"]
    expected = cli_page(tmp_path, "report", *files, "--occupant", BELTED)
    monkeypatch.chdir(REPO)
    html = rttf.report(files, occupant=BELTED)
    assert without_command(html) == without_command(expected)
    # The call with its occupant is the page's "Command:" line.
    assert command_of(html) == f"rttf.report({files[0]!r}, occupant={BELTED!r})"


# Bad specifications: the message is the CLI's (clap quotes the parser's).
BAD_SPECS = [
    "belted",
    "belted:slack=5,frequency=7.8Hz",
    "belted:slack=5mm,frequency=200Hz",
    "belted:slack=5mm,frequency=8Hz,stiffness=3",
    "dummy:rear",
    "dummy:driver:knee",
    "strapped",
]


def cli_occupant_message(spec: str) -> str:
    r = subprocess.run(
        [rttf_sim(), "evaluate", "--occupant", spec, "examples/pulses/kelvin_35mph_c600mm_tm75ms.csv"],
        cwd=REPO, capture_output=True, text=True,
    )
    assert r.returncode == 2
    prefix = f"error: invalid value '{spec}' for '--occupant <SPEC>': "
    (line,) = [l for l in r.stderr.splitlines() if l.startswith(prefix)]
    return line[len(prefix):]


@pytest.mark.parametrize("spec", BAD_SPECS)
def test_a_bad_spec_is_a_config_error_with_the_cli_message(spec, tmp_path):
    message = cli_occupant_message(spec)
    p = rttf.read(EXAMPLES / "kelvin_35mph_c600mm_tm75ms.csv")
    calls = [
        lambda: rttf.evaluate(p, occupant=spec),
        lambda: rttf.batch(EXAMPLES, occupant=spec),
        lambda: rttf.report(p, occupant=spec),
        lambda: rttf.Evaluator(sample_rate_hz=10_000, occupant=spec),
    ]
    for call in calls:
        with pytest.raises(rttf.ConfigError) as info:
            call()
        assert str(info.value) == message
    matrix = tmp_path / "m.csv"
    matrix.write_text(f"file,mode,impact_speed_mps,class\n{EXAMPLES / 'kelvin_35mph_c600mm_tm75ms.csv'},frontal,15,must\n")
    for call in (
        lambda: rttf.score(matrix, occupant=spec),
        lambda: rttf.calibrate(matrix, algorithm="window", occupant=spec),
    ):
        with pytest.raises(rttf.ConfigError) as info:
            call()
        assert str(info.value) == message


def test_a_dummy_of_a_test_without_one_is_the_clis_input_error(monkeypatch):
    monkeypatch.chdir(REPO)
    rel = "examples/pulses/kelvin_35mph_c600mm_tm75ms.csv"
    with pytest.raises(rttf.InputError) as info:
        rttf.evaluate(rttf.read(rel), occupant="dummy:driver")
    assert "no driver chest x acceleration by the dummy rule" in str(info.value)
    r = subprocess.run([rttf_sim(), "evaluate", "--occupant", "dummy:driver", rel], cwd=REPO, capture_output=True, text=True)
    assert r.returncode == 2 and f"rttf-sim: {info.value}" in r.stderr.splitlines()


# The streaming core with a restraint.


@pytest.mark.parametrize(
    "name", ["kelvin_35mph_c600mm_tm75ms.csv", "halfsine_48kmh_90ms_noise.csv", "truck_35mph_c23in_tm75ms_tesw.csv"]
)
@pytest.mark.parametrize("spec", [BELTED, "belted:slack=20mm,frequency=6Hz,damping=0.2"])
def test_evaluator_step_block_with_a_restraint_equals_evaluates_belted_rttf(name, spec):
    p = rttf.read(EXAMPLES / name)
    clearances = (0.127, 0.2)
    ref = rttf.evaluate(p, clearances=clearances, occupant=spec)
    ev, stream = evaluator_like_evaluate(p, clearances, occupant=spec)
    for chunk in np.array_split(stream, 5):
        ev.step_block(chunk)
    st = ev.status()
    for c, r in zip(st["clearances"], ref.clearances):
        # The core's requirement is the belted occupant's...
        assert c["rttf_s"] == r.rttf_belted_s
        assert c["t_clearance_s"] == r.t_belted_s
        assert c["known_step"] == r.rttf_belted_known_step
        assert c["contact_velocity_mps"] == r.contact_velocity_mps
        # ... and free flight is beside it.
        assert c["rttf_free_flight_s"] == r.rttf_s
        assert c["t_free_flight_s"] == r.t_clearance_s
        assert c["has_free_flight"] == (r.t_clearance_s is not None)
    o = ref.occupant
    assert st["has_occupant"]
    assert st["occupant_peak_decel_mps2"] == o.peak_decel_mps2
    assert st["occupant_peak_s"] == o.t_peak_s
    assert st["occupant_contact_s"] == o.t_contact_s
    assert st["ridedown_efficiency"] == o.ridedown_efficiency
    for k in ("occupant_travel_m", "occupant_velocity_mps", "occupant_decel_mps2"):
        assert isinstance(st[k], float) and math.isfinite(st[k]), k


def test_evaluator_restraint_from_the_identified_dummy_equals_dummy_driver():
    path = recorded(CAMRY)
    fit = rttf.identify_occupant(path)
    spec = f"belted:slack={fit['slack_m']}m,frequency={fit['frequency_hz']}Hz,damping={fit['damping']}"
    p = rttf.read(path)
    ref = rttf.evaluate(p, occupant="dummy:driver")
    ev, stream = evaluator_like_evaluate(p, (0.127,), occupant=spec)
    ev.step_block(stream)
    c = ev.status()["clearances"][0]
    assert c["rttf_s"] == ref.clearances[0].rttf_belted_s
    assert c["rttf_free_flight_s"] == ref.clearances[0].rttf_s


def test_evaluator_status_without_a_restraint_has_none_for_the_occupant():
    for occupant in (None, "unbelted"):
        ev = rttf.Evaluator(sample_rate_hz=10_000, occupant=occupant)
        ev.step_block(np.full(600, -20.0))
        st = ev.status()
        assert st["has_occupant"] is False
        for k in (
            "occupant_travel_m", "occupant_velocity_mps", "occupant_decel_mps2",
            "occupant_peak_decel_mps2", "occupant_peak_s", "occupant_contact_s", "ridedown_efficiency",
        ):
            assert st[k] is None, k
        c = st["clearances"][0]
        # Unbelted, free flight is the requirement.
        assert c["has_free_flight"] and c["t_free_flight_s"] == c["t_clearance_s"]
        assert c["rttf_free_flight_s"] == c["rttf_s"]
        # V* = A t_clearance, A = 20 g.
        assert c["contact_velocity_mps"] == pytest.approx(196.133 * c["t_clearance_s"], rel=1e-5)


def test_evaluator_belted_square_wave_is_the_closed_form():
    a = 20 * 9.80665
    ev = rttf.Evaluator(sample_rate_hz=10_000, occupant=BELTED, v0=45.0)
    ev.step_block(np.full(900, -20.0))
    st = ev.status()
    t_s, t_c, v_c = belted_square_wave(a, 0.005, 2 * math.pi * 8.0, 0.127)
    assert st["occupant_contact_s"] == pytest.approx(t_s, abs=2e-6)
    c = st["clearances"][0]
    assert c["t_clearance_s"] == pytest.approx(t_c, abs=2e-6)
    assert c["contact_velocity_mps"] == pytest.approx(v_c, rel=1e-4)
    assert c["t_free_flight_s"] == pytest.approx(math.sqrt(2 * 0.127 / a), abs=2e-6)
    assert st["ridedown_efficiency"] is not None and 0.0 < st["ridedown_efficiency"] < 1.0


def test_evaluator_refuses_a_dummy_with_a_clear_message():
    with pytest.raises(rttf.ConfigError, match=r"dummy:driver:chest.*reads no file.*rttf\.identify_occupant"):
        rttf.Evaluator(sample_rate_hz=10_000, occupant="dummy:driver")


# rttf.identify_occupant against `rttf-sim occupant`.


@pytest.mark.parametrize(
    "kw,flags",
    [
        ({}, []),
        (
            {"fit_damping": True, "until": 0.08, "clearances": (0.1, 0.2), "inflation": 0.025},
            ["--fit-damping", "--until", "80ms", "--clearance", "100mm", "--clearance", "200mm", "--inflation", "25ms"],
        ),
        ({"segment": "pelvis", "v0": 16.0}, ["--segment", "pelvis", "--v0", "16m/s"]),
    ],
)
def test_identify_occupant_equals_the_cli(kw, flags, monkeypatch):
    recorded(CAMRY)
    monkeypatch.chdir(SHARED)
    got = rttf.identify_occupant(CAMRY, **kw)
    (line,) = cli_json("occupant", CAMRY, "--format", "json", *flags, cwd=SHARED)
    assert got == line
    assert got["seat"] == "driver" and got["segment"] == kw.get("segment", "chest")


def test_identify_occupant_of_the_camry():
    fit = rttf.identify_occupant(recorded(CAMRY))
    # The fitted model reaches 127 mm later than free flight, earlier than
    # the end of the window, and its RTTF is that time less 30 ms.
    c = fit["clearances"][0]
    assert c["t_free_flight_s"] < c["t_model_s"] < fit["until_s"]
    assert c["rttf_model_s"] == pytest.approx(c["t_model_s"] - 0.030, abs=1e-12)
    assert 0.5 <= fit["frequency_hz"] <= 100.0 and fit["damping"] == 0.0 and not fit["damping_fitted"]


def test_identify_occupant_errors(monkeypatch):
    monkeypatch.chdir(REPO)
    rel = "examples/pulses/ev5/BARRIER14"
    with pytest.raises(rttf.InputError) as info:
        rttf.identify_occupant(rel)
    assert "no driver chest x acceleration by the dummy rule" in str(info.value)
    r = subprocess.run([rttf_sim(), "occupant", rel], cwd=REPO, capture_output=True, text=True)
    assert r.returncode == 2 and f"rttf-sim: {info.value}" in r.stderr.splitlines()
    with pytest.raises(rttf.ConfigError, match='seat: unknown seat "rear": expected driver, passenger'):
        rttf.identify_occupant(rel, seat="rear")
    with pytest.raises(rttf.ConfigError, match='segment: unknown segment "knee"'):
        rttf.identify_occupant(rel, segment="knee")
    with pytest.raises(rttf.ConfigError, match="clearances"):
        rttf.identify_occupant(rel, clearances=())
    with pytest.raises(rttf.ConfigError, match="v0 -1: a finite, positive speed, m/s"):
        rttf.identify_occupant(rel, v0=-1.0)


def test_identify_occupant_window_error_is_the_clis():
    path = recorded(CAMRY)
    with pytest.raises(rttf.InputError) as info:
        rttf.identify_occupant(path, until=1.0)
    assert "--until 1 s: past the end of the record" in str(info.value)
    r = subprocess.run([rttf_sim(), "occupant", str(path), "--until", "1s"], capture_output=True, text=True)
    assert r.returncode == 2 and f"rttf-sim: {info.value}" in r.stderr.splitlines()
