"""Attribute views over the dictionaries the Rust library produces.

An `Evaluation` is its JSON dictionary (the line `rttf-sim evaluate --format
json` prints); its attributes are that dictionary's keys, so a field the
library adds is an attribute at once, with no copy of the field list here.
The belted occupant's keys, absent from the JSON when the occupant is
unbelted, read as None (their names are the library's: the extension
module's `_BELTED_CLEARANCE_KEYS`, from the serialization of
`rttf_sim::evaluate::BeltedClearance`, and the report's `occupant`).
"""

from __future__ import annotations

import json
import os
from typing import Any, ClassVar, Dict, FrozenSet, List, Optional, Type, Union

from . import _rttf

PathLike = Union[str, "os.PathLike[str]"]


def write_page(html: str, path: Optional[PathLike]) -> str:
    """`html` written to `path` (UTF-8), returning the path as a string; or
    `html` itself when `path` is None."""
    if path is None:
        return html
    with open(path, "w", encoding="utf-8") as f:
        f.write(html)
    return os.fspath(path)


def _wrap(value: Any, cls: "Optional[Type[Record]]" = None) -> Any:
    if isinstance(value, dict):
        return (cls or Record)(value)
    if isinstance(value, list):
        return [_wrap(v, cls) for v in value]
    return value


class Record:
    """Read-only attribute access to a dictionary (nested ones too)."""

    __slots__ = ("_data",)
    # Keys that may be absent from the dictionary and then read as None.
    _absent: ClassVar[FrozenSet[str]] = frozenset()
    # The view class of a nested dictionary (or list of them), by key.
    _nested: ClassVar[Dict[str, "Type[Record]"]] = {}

    def __init__(self, data: Dict[str, Any]) -> None:
        object.__setattr__(self, "_data", data)

    def __getattr__(self, name: str) -> Any:
        try:
            value = self._data[name]
        except KeyError:
            if name in self._absent:
                return None
            raise AttributeError(
                f"{type(self).__name__} has no field {name!r}; fields: {', '.join(self._data)}"
            ) from None
        return _wrap(value, self._nested.get(name))

    def __setattr__(self, name: str, value: Any) -> None:
        raise AttributeError(f"{type(self).__name__} is read-only")

    def __dir__(self) -> List[str]:
        return sorted(set(self._data) | self._absent | set(super().__dir__()))

    def to_dict(self) -> Dict[str, Any]:
        """A copy of the dictionary."""
        return json.loads(json.dumps(self._data))

    def __eq__(self, other: object) -> bool:
        return isinstance(other, Record) and self._data == other._data

    def __repr__(self) -> str:
        return f"{type(self).__name__}({self._data!r})"


class Clearance(Record):
    """One clearance of an `Evaluation`: the belted occupant's keys
    (`t_belted_s`, `rttf_belted_s`, `rttf_belted_known_step`,
    `margin_belted_s`, `contact_velocity_mps`) are None when unbelted."""

    __slots__ = ()
    _absent = frozenset(_rttf._BELTED_CLEARANCE_KEYS)


class Evaluation(Record):
    """The evaluation of one pulse: every value `rttf-sim evaluate` reports.

    SI units (s, m, m/s, m/s^2), times from the file's time zero; a value
    that does not exist is None. Attributes are the keys of `to_dict()`:
    `file`, `channel`, `v0_mps`, `v0_source`, `delta_v_mps`,
    `dynamic_crush_m`, `t_dynamic_crush_s`, `olc_g`, `peak_decel_mps2`,
    `restitution`, `clearances` (one record per clearance: `clearance_m`,
    `t_clearance_s`, `rttf_s`, `fire_required_s`, `margin_s`,
    `v_contact_mps`, `closed_form.sine.rttf_s`, ...; with a belted
    occupant also `t_belted_s`, `rttf_belted_s`, `margin_belted_s`,
    `contact_velocity_mps`, None when unbelted), `occupant` (the belted
    occupant: `model`, `slack_m`, `frequency_hz`, `damping`, `t_contact_s`,
    `peak_decel_mps2`, `t_peak_s`, `ridedown_efficiency`; None when
    unbelted), `faults`, `degraded`, `warnings`, ...

    `to_dict()` equals, key for key and value for value, the line
    `rttf-sim evaluate --format json` prints for the same input and options
    (it is parsed from the line the same library function makes).
    `trace()` gives the kinematic traces as the core integrated them.
    """

    __slots__ = ("_native", "_parsed")
    _absent = frozenset({"occupant"})
    _nested = {"clearances": Clearance}

    def __init__(self, native: Any) -> None:
        # The JSON line is parsed on first use: evaluating stays as cheap as
        # the core (a batch of thousands never parses what it does not read).
        object.__setattr__(self, "_native", native)
        object.__setattr__(self, "_parsed", None)

    @property
    def _data(self) -> Dict[str, Any]:  # type: ignore[override]
        if self._parsed is None:
            object.__setattr__(self, "_parsed", json.loads(self._native.json))
        return self._parsed

    def to_json(self) -> str:
        """The JSON line, exactly as `rttf-sim evaluate --format json` prints it."""
        return self._native.json

    def trace(self) -> Dict[str, Any]:
        """The traces from time zero, as the core integrated them, sample by
        sample: a dict of float64 numpy arrays `t` (s), `decel` (m/s^2,
        positive slowing, as the core conditioned it), `dv` (m/s), `travel`
        (m, the unbelted occupant's travel relative to the vehicle) and
        `crush` (m, vehicle displacement `v0 t - travel`; NaN without v0).
        A batch result reads its file again."""
        return self._native.trace()

    def __repr__(self) -> str:
        d = self._data
        rttf = ", ".join(
            "-" if c["rttf_s"] is None else f"{c['rttf_s'] * 1e3:.2f} ms" for c in d["clearances"]
        )
        return (
            f"Evaluation(file={d['file']!r}, channel={d['channel']!r}, v0={d['v0_mps']:.3f} m/s, "
            f"dv={d['delta_v_mps']:.3f} m/s, rttf=[{rttf}])"
        )


class Scorecard:
    """A matrix judged: `rttf-sim score --format json`, as Python objects.

    events: one dict per event, equal to the event lines of `rttf-sim score
        --format json` (file, line, class, class_source, mode,
        impact_speed_mps, delta_v_mps, t_clearance_s, rttf_s, fire_s,
        margin_s, verdict, nominal_fire_s, worst_case, runs).
    summary: a dict equal to its summary line's `summary` (events, must_fire,
        on_time, late, missed, no_fire, false_fire, may_fire, late_fire,
        worst_margin_s, lateness_bands, runs, failed, source).
    to_html(path): its review page, as `rttf-sim score --html` writes it
        (for `rttf.calibrate`'s, as `calibrate --html`, with the search).
    """

    __slots__ = ("events", "summary", "_json", "_native", "_command")

    def __init__(self, native: Any, command: str) -> None:
        # native: the extension's scorecard (its JSON lines and its page);
        # command: the call that made it, as the page's head names it.
        self._native = native
        self._command = command
        self._json: str = native.json
        lines = [json.loads(line) for line in self._json.splitlines() if line.strip()]
        self.events: List[Dict[str, Any]] = lines[:-1]
        self.summary: Dict[str, Any] = lines[-1]["summary"]

    def to_html(self, path: Optional[PathLike] = None) -> str:
        """The scorecard's review page: one self-contained HTML file, the
        page `rttf-sim score --html` (or `calibrate --html`) writes for the
        same matrix and options, made by the same library function; only its
        "Command:" line differs (it names this call). The event panels read
        each event's file again.

        path: where to write it (UTF-8); None: return the HTML text instead.
        Returns the path written, as a string, or the HTML text.
        """
        return write_page(self._native.html(self._command), path)

    @property
    def failed(self) -> bool:
        """Whether any event is a false fire, a miss or a late must-fire."""
        return bool(self.summary["failed"])

    def to_json(self) -> str:
        """The JSON lines, exactly as `rttf-sim score --format json` prints them."""
        return self._json

    def to_pandas(self) -> Any:
        """The events as a pandas DataFrame (pandas must be installed)."""
        try:
            import pandas as pd  # type: ignore[import-untyped]
        except ImportError as e:  # pragma: no cover - depends on the environment
            raise ImportError("Scorecard.to_pandas() needs pandas: pip install pandas") from e
        return pd.DataFrame.from_records(self.events)

    def __repr__(self) -> str:
        s = self.summary
        return (
            f"Scorecard({s['events']} events, {s['on_time']} on time, {s['late']} late, "
            f"{s['missed']} missed, {s['false_fire']} false fires; "
            f"{'FAILED' if s['failed'] else 'passed'}; fire times: {s['source']})"
        )
