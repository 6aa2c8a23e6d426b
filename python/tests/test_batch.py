"""rttf.batch: the CLI's walk, in parallel, one bad file one InputError."""

from __future__ import annotations

import shutil
import threading
import time
from pathlib import Path

import pytest

import rttf
from conftest import EXAMPLES, FIXTURES, REPO, cli_json


def test_batch_walks_like_the_cli_and_keeps_going_past_bad_files(tmp_path, monkeypatch):
    root = tmp_path / "tests"
    shutil.copytree(EXAMPLES, root / "examples")
    shutil.copytree(FIXTURES / "csv/bad", root / "bad")
    (root / "notes.txt.bak").write_text("not a pulse")
    monkeypatch.chdir(tmp_path)
    items = rttf.batch("tests", jobs=2, clearances=(0.127, 0.2))
    files = [i.file if isinstance(i, rttf.Evaluation) else i.path for i in items]
    assert files == sorted(files)
    good = [i for i in items if isinstance(i, rttf.Evaluation)]
    bad = [i for i in items if isinstance(i, rttf.InputError)]
    assert len(good) + len(bad) == len(items)
    # Every bad fixture is one InputError with its path, none dropped.
    assert sorted(Path(e.path).name for e in bad) == sorted(p.name for p in (FIXTURES / "csv/bad").iterdir())
    # The good ones: the four example CSVs, the EV5 and the ISO-MME test.
    assert len(good) == 6
    # Each equals `rttf-sim evaluate` on the same file.
    for ev in good:
        (line,) = cli_json("evaluate", "--format", "json", "--clearance", "0.127m", "--clearance", "0.2m", ev.file, cwd=tmp_path)
        assert ev.to_dict() == line
    # And the CLI's batch finds the same files (its JSON summary).
    out = tmp_path / "summary.json"
    cli_json("batch", "tests", "--out", str(out), "-j", "2", cwd=tmp_path, ok_codes=(1,))
    import json

    rows = json.loads(out.read_text())
    assert [r["file"] for r in rows] == files


def test_a_missing_path_is_an_input_error_in_the_list(tmp_path):
    items = rttf.batch([tmp_path / "nope", EXAMPLES / "barrier_14mph_c10in_sine.csv"])
    assert isinstance(items[1], rttf.Evaluation) or isinstance(items[0], rttf.Evaluation)
    errors = [i for i in items if isinstance(i, rttf.InputError)]
    assert len(errors) == 1 and errors[0].path.endswith("nope")


def test_batch_releases_the_gil(tmp_path):
    # Many copies of one file: while the batch runs, a Python thread runs too.
    src = EXAMPLES / "halfsine_48kmh_90ms_noise.csv"
    for i in range(200):
        shutil.copy(src, tmp_path / f"p{i:03}.csv")
    ticks = []
    stop = threading.Event()

    def tick():
        while not stop.is_set():
            ticks.append(time.perf_counter())
            time.sleep(0.001)

    t = threading.Thread(target=tick)
    t.start()
    start = time.perf_counter()
    items = rttf.batch(tmp_path, jobs=1)
    end = time.perf_counter()
    stop.set()
    t.join()
    assert len(items) == 200 and all(isinstance(i, rttf.Evaluation) for i in items)
    during = [x for x in ticks if start < x < end]
    # With the GIL held throughout, the thread could not tick at all.
    assert end - start < 0.05 or len(during) >= 3
    # Same results as one by one.
    assert items[0].to_dict()["clearances"] == rttf.evaluate(rttf.read(src)).to_dict()["clearances"]


def test_batch_trace_reads_the_file_again():
    (ev,) = rttf.batch([EXAMPLES / "barrier_14mph_c10in_sine.csv"])
    direct = rttf.evaluate(rttf.read(EXAMPLES / "barrier_14mph_c10in_sine.csv")).trace()
    tr = ev.trace()
    assert all((tr[k] == direct[k]).all() or k == "crush" for k in tr)


def test_bad_jobs_is_a_config_error():
    with pytest.raises(rttf.ConfigError):
        rttf.batch([EXAMPLES], jobs=0)
