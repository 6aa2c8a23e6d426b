"""rttf.report and Scorecard.to_html: the page of `rttf-sim report` and
`score`/`calibrate --html` for the same input, made by the same library
functions. The pages are compared byte for byte, except the one line that
must differ: the head's "Command: ..." names the CLI's command line on one
and the Python call on the other."""

from __future__ import annotations

import html as html_text
import math
import re
import warnings
from pathlib import Path

import pytest

import rttf
from conftest import EXAMPLES, REPO, cli, cli_json, recorded

COMMAND = re.compile(r'<p class="meta">Command: [^<]*</p>')


def command_of(page: str) -> str:
    """The page's "Command:" line, unescaped."""
    (line,) = COMMAND.findall(page)
    return html_text.unescape(line[len('<p class="meta">Command: ') : -len("</p>")])


def without_command(html: str) -> str:
    """The page with its "Command:" line (the one line that differs) cut."""
    assert len(COMMAND.findall(html)) == 1, "one Command: line in the head"
    return COMMAND.sub("", html)


def cli_page(tmp_path: Path, *args: str, ok_codes=(0,), name="cli.html", flag="-o") -> str:
    out = tmp_path / name
    cli(*args, flag, str(out), cwd=REPO, ok_codes=ok_codes)
    return out.read_text(encoding="utf-8")


FILES = ["examples/pulses/barrier_14mph_c10in_sine.csv", "examples/pulses/kelvin_35mph_c600mm_tm75ms.csv"]
OPTIONS = ["--clearance", "127mm", "--clearance", "200mm", "--fire-at", "12ms"]
KW = dict(clearances=(0.127, 0.2), fire_at=0.012)


def test_report_is_the_cli_page_and_a_bad_file_is_a_section(tmp_path, monkeypatch):
    bad = tmp_path / "bad.csv"
    bad.write_text("time_s,accel_g\n0,-1\n0.0001,-2\n0.0002,abc\n")
    # One bad file: exit 2 for the CLI, a RuntimeWarning naming it here.
    expected = cli_page(tmp_path, "report", *FILES, str(bad), *OPTIONS, ok_codes=(2,))
    monkeypatch.chdir(REPO)
    out = tmp_path / "py.html"
    with pytest.warns(RuntimeWarning, match=r"bad\.csv:4"):
        written = rttf.report([*FILES, bad], out, **KW)
    assert written == str(out)
    html = out.read_text(encoding="utf-8")
    assert without_command(html) == without_command(expected)
    # The failed section names the file, the line and the value.
    assert 'class="test failed"' in html and "bad.csv:4" in html and "abc" in html
    assert command_of(html).startswith("rttf.report([") and command_of(html).endswith(
        "clearances=(0.127, 0.2), fire_at=0.012)"
    )
    # Without `out`: the HTML text itself.
    with pytest.warns(RuntimeWarning):
        assert rttf.report([*FILES, bad], **KW) == html


def test_a_pulse_is_reported_as_its_file(monkeypatch, tmp_path):
    monkeypatch.chdir(REPO)
    from_files = rttf.report(FILES, **KW)
    pulses = [rttf.read(f) for f in FILES]
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        from_pulses = rttf.report(pulses, **KW)
    assert without_command(from_pulses) == without_command(from_files)
    # One pulse (not in a list), from arrays: a section without a format.
    p = pulses[0]
    arrays = rttf.Pulse.from_arrays(p.t, p.accel_mps2, unit="m/s^2", v0=p.v0_mps, file="made-here")
    html = rttf.report(arrays)
    assert html.count('<section class="test"') == 1 and "made-here" in html
    assert "<th>format</th><td class=\"w\">–</td>" in html


def test_report_of_a_real_test_is_the_cli_page(tmp_path):
    camry = recorded("nhtsa-10146-camry-2018-ncap/v10146.EV5")
    expected = cli_page(tmp_path, "report", str(camry), "--cfc", "180", *OPTIONS)
    page = rttf.report(camry, cfc=180, **KW)
    assert without_command(page) == without_command(expected)
    # The redundant channel (099) was compared, as by the CLI; so for a
    # Pulse read from the file.
    assert "redundant_dv" in page
    assert without_command(rttf.report(rttf.read(camry), cfc=180, **KW)) == without_command(expected)


def write_two_vehicle_test(d: Path) -> Path:
    """A made-up EV5 vehicle-to-vehicle test at 12.5 kHz: two vehicles, each
    with a CG accelerometer and a dummy's head (as host-sim/tests/multi_vehicle.rs)."""
    rate, length = 12_500.0, 0.08
    nfp, nlp = -125, 1875

    def curve(amp_g: float) -> str:
        rows = []
        for k in range(nfp, nlp + 1):
            t = k / rate
            a = -amp_g * math.sin(math.pi * t / length) if 0.0 <= t <= length else 0.0
            rows.append(f"{t:.6f}\t{a:.9f}\n")
        return "".join(rows)

    header = "# made up for rttf's tests: not a real test\n----- EV5 -----\n----- TEST -----\n"
    header += "V5|RTTF V2V FIXTURE|VEHICLE|01/JAN/2024|RTTF|NONE|V2V|RES|VTV|CON|DRY|20|OTH|OTH|100.0|0|0|0|4|MADE UP\n"
    header += "----- VEHICLE -----\n"
    for n in (1, 2):
        header += f"{n}{'|' * 40}|50.0|\n"
    header += "----- INSTRUMENTATION -----\n"
    curno = 0
    for veh in (1, 2):
        for loc, att, desc, amp in (
            ("01", "HDCG", "DRIVER HEAD X", 40.0 + 10.0 * veh),
            ("NA", "VECG", "VEHICLE CG X", 10.0 + 10.0 * veh),
        ):
            curno += 1
            header += (
                f"{veh}|{curno}|AC|{loc}|{att}|XG|SEC|G'S|2800|MADE UP|01/JAN/2024|1000|1|50.0|{nfp}|{nlp}|80|AM|P|{desc}\n"
            )
            (d / f"V2V.{curno:03}").write_text(curve(amp))
    header += "----- END -----\n"
    (d / "V2V.EV5").write_text(header)
    return d / "V2V.EV5"


def test_batch_takes_the_clis_channel_and_vehicle(tmp_path):
    ev5 = write_two_vehicle_test(tmp_path)
    # vehicle="all": one result per vehicle, equal to `evaluate --vehicle all`.
    items = rttf.batch(tmp_path, vehicle="all")
    expected = cli_json("evaluate", str(ev5), "--vehicle", "all", "--format", "json")
    assert [i.to_dict() for i in items] == expected
    assert [i.vehicle for i in items] == [1, 2]
    # vehicle=2 alone.
    (two,) = rttf.batch(tmp_path, vehicle=2)
    assert two.to_dict() == expected[1]
    # channel: EV5 curve 1, the driver's head: flagged, as the CLI flags it.
    (head,) = rttf.batch([ev5], channel="1")
    (line,) = cli_json("evaluate", str(ev5), "--channel", "1", "--format", "json")
    assert head.to_dict() == line
    assert "channel_not_vehicle" in [f["code"] for f in line["quality"]]
    # A vehicle the test does not have is an InputError in the list, with
    # the CLI's message.
    (missing,) = rttf.batch([ev5], vehicle=3)
    assert isinstance(missing, rttf.InputError) and "no vehicle 3 in this test (its vehicles: 1, 2)" in str(missing)
    with pytest.raises(rttf.ConfigError, match="vehicle"):
        rttf.batch([ev5], vehicle="both")
    with pytest.raises(rttf.ConfigError, match="vehicle"):
        rttf.batch([ev5], vehicle=0)


def test_report_of_every_vehicle_is_the_cli_page(tmp_path):
    ev5 = write_two_vehicle_test(tmp_path)
    expected = cli_page(tmp_path, "report", str(ev5), "--vehicle", "all")
    page = rttf.report(ev5, vehicle="all")
    assert page.count('<section class="test"') == 2
    assert without_command(page) == without_command(expected)


@pytest.fixture(scope="module")
def matrix(tmp_path_factory) -> Path:
    d = tmp_path_factory.mktemp("m")
    cli("matrix", "-o", str(d))
    return d / "matrix.csv"


def test_scorecard_page_is_the_cli_page(matrix, tmp_path):
    algorithm = "window:window=20ms,threshold=1.67m/s"
    expected = cli_page(tmp_path, "score", str(matrix), "--algorithm", algorithm, ok_codes=(1,), flag="--html")
    card = rttf.score(matrix, algorithm=algorithm)
    out = tmp_path / "card.html"
    assert card.to_html(out) == str(out)
    html = out.read_text(encoding="utf-8")
    assert without_command(html) == without_command(expected)
    assert command_of(html) == f"rttf.score({str(matrix)!r}, algorithm={algorithm!r})"
    # rttf.report takes a scorecard too; evaluation options do not apply.
    assert rttf.report(card) == html
    with pytest.raises(rttf.ConfigError, match="clearances"):
        rttf.report(card, clearances=(0.2,))


def test_calibration_page_is_the_cli_page(matrix, tmp_path):
    expected = cli_page(tmp_path, "calibrate", str(matrix), "--algorithm", "window", ok_codes=(0, 1), flag="--html")
    cal = rttf.calibrate(matrix, algorithm="window")
    html = cal.to_html()
    assert without_command(html) == without_command(expected)
    assert "The search" in html and rttf.report(cal) == html


def test_a_python_algorithms_scorecard_has_a_page(matrix):
    class Never:
        def reset(self):
            pass

        def decide(self, inp):
            return False

    html = rttf.score(matrix, algorithm=Never()).to_html()
    assert "Python algorithm" in html and command_of(html) == f"rttf.score({str(matrix)!r}, algorithm=Never())"
    assert html.count("missed") >= 1
