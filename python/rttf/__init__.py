"""rttf: the required time to fire (RTTF) of airbag crash sensing, in Python.

The same Rust code as the `rttf-sim` command line and the firmware, bit for
bit: read every crash-test format rttf reads, evaluate files and numpy arrays,
stream samples through the core, build model pulses, and score fire
algorithms (built-in ones, or your own written in Python) on a test matrix.

    import rttf
    p = rttf.read("tests/v10146.EV5")            # or rttf.Pulse.from_arrays(t, a)
    ev = rttf.evaluate(p, clearances=(0.127, 0.2))
    print(ev.clearances[0].rttf_s, ev.delta_v_mps)
    tr = ev.trace()                               # numpy: t, decel, dv, travel, crush

Units are SI (s, m, m/s, m/s^2) and signs SAE J211 (a frontal deceleration
is negative) unless a name says otherwise. See `help(rttf.evaluate)`,
`help(rttf.batch)`, `help(rttf.Evaluator)`, `help(rttf.models)`,
`help(rttf.score)`, `help(rttf.report)`, `help(rttf.identify_occupant)`.

The occupant (`occupant=`, the `--occupant` syntax of the CLI, parsed by the
same code): "unbelted" (free flight, the default), "belted:slack=5mm,
frequency=7.8Hz[,damping=0.2]" (the restrained occupant, with units), or
"dummy:driver|passenger[:chest|pelvis|head]" (the restraint identified from
the test's own dummy, as `rttf.identify_occupant` fits it).
"""

from __future__ import annotations

import json
import os
import warnings
from typing import Any, Dict, Iterable, List, NamedTuple, Optional, Sequence, Tuple, Union

try:
    from typing import Protocol
except ImportError:  # pragma: no cover
    Protocol = object  # type: ignore

from . import _rttf, models
from ._rttf import ConfigError, Evaluator, InputError, Pulse, SensingInput
from ._views import Evaluation, Record, Scorecard, write_page

__version__: str = _rttf.__version__

PathLike = Union[str, "os.PathLike[str]"]


class FireAlgorithm(Protocol):
    """What `rttf.score(algorithm=...)` takes besides a built-in's name: any
    object with these two methods."""

    def reset(self) -> None:
        """Forget the event: called before each event's first step."""

    def decide(self, inp: SensingInput) -> bool:
        """Whether to fire at this step (latched: the first True counts)."""
        ...

__all__ = [
    "Calibration",
    "ConfigError",
    "Evaluator",
    "FireAlgorithm",
    "Scorecard",
    "SensingInput",
    "calibrate",
    "models",
    "score",
    "Evaluation",
    "InputError",
    "Pulse",
    "Record",
    "batch",
    "evaluate",
    "identify_occupant",
    "read",
    "report",
]


def read(
    path: PathLike,
    *,
    channel: Optional[str] = None,
    vehicle: int = 1,
    keep_padding: bool = False,
) -> Pulse:
    """Read one acceleration channel of a crash test.

    path: a CSV file; an ISO-MME test (its folder, `.mme` file or `.zip`); an
        NHTSA EV5 test (its `.EV5` header, folder or `.zip`); an NHTSA
        per-curve TSV file (`vNNNNNtsv.CCC`): every format `rttf-sim` reads.
    channel: which channel (a CSV column; an ISO-MME code pattern with `?`
        and `*`; an EV5 curve number or words); None: the vehicle pulse by
        the rule (vehicle CG X, else rear-seat crossmember X, else sill,
        pillar, floor or seat X).
    vehicle: which vehicle of a test with several, from 1.
    keep_padding: keep NHTSA's trailing zero padding instead of cutting it.

    Returns a `Pulse` (m/s^2, SAE J211 sign). Raises `InputError` (`.path`,
    `.line`) with the message `rttf-sim` prints.
    """
    return _rttf.read(os.fspath(path), channel=channel, vehicle=vehicle, keep_padding=keep_padding)


def evaluate(
    pulse: Pulse,
    *,
    clearances: Sequence[float] = (0.127,),
    inflation: float = 0.030,
    cfc: Union[None, int, str] = None,
    v0: Optional[float] = None,
    remove_bias: bool = False,
    fire_at: Optional[float] = None,
    occupant: str = "unbelted",
) -> Evaluation:
    """Evaluate a pulse through the rttf core, as `rttf-sim evaluate` does.

    pulse: a `Pulse` (`rttf.read(...)` or `rttf.Pulse.from_arrays(...)`).
    clearances: clearances of the unbelted occupant to the deployed bag, m
        (1 to 8; default 5 in = 0.127 m).
    inflation: the bag's inflation time, s (default 0.030).
    cfc: CFC filter applied first (phaseless, SAE J211-1): None, 60, 180,
        600, 1000, "cfc180", "iso:180" (ISO 6487 variant), ...
    v0: impact speed, m/s, overriding the file's; without either it is taken
        as the largest velocity change (a warning says so).
    remove_bias: subtract the mean of the pre-trigger samples first.
    fire_at: the sensing algorithm's fire time, s from time zero: each
        clearance then has a `margin_s` (RTTF - fire time).
    occupant: the `--occupant` specification: "unbelted" (default, free
        flight), "belted:slack=LEN,frequency=FREQ[,damping=Z]" (units
        required: "belted:slack=5mm,frequency=7.8Hz"; slack 0 to 1000 m,
        frequency 0.5 to 100 Hz, damping ratio 0 to below 2), or
        "dummy:driver|passenger[:chest|pelvis|head]" (the restraint
        identified from the dummy of the pulse's test file). Belted, each
        clearance also has `t_belted_s`, `rttf_belted_s` (s),
        `rttf_belted_known_step`, `margin_belted_s` (s) and
        `contact_velocity_mps` (m/s), and `ev.occupant` the restraint and
        its figures (`model`, `slack_m`, `frequency_hz`, `damping`,
        `t_contact_s`, `peak_decel_mps2`, `t_peak_s`,
        `ridedown_efficiency`); unbelted, these attributes are None (and
        absent from `to_dict()`, as from the CLI's JSON).

    Returns an `Evaluation`: `to_dict()` equals the JSON line `rttf-sim
    evaluate --format json` prints for the same input and options; the
    same values are attributes (`ev.delta_v_mps`, `ev.clearances[0].rttf_s`,
    `ev.olc_g`, ...); `ev.trace()` gives the integrated traces.

    Raises `ConfigError` for options out of range or an occupant not
    understood (with the CLI's message), `InputError` for a record the core
    cannot take (no sample at time zero, a sample rate outside 1 to 100
    kHz, a dummy that cannot be identified).
    """
    plan = _rttf.eval_plan(list(clearances), inflation, cfc, v0, remove_bias, fire_at, occupant, None, 1, False)
    return Evaluation(_rttf.evaluate_pulse(pulse, plan))


def batch(
    paths: Union[PathLike, Iterable[PathLike]],
    *,
    jobs: Optional[int] = None,
    channel: Optional[str] = None,
    vehicle: Union[int, str] = 1,
    keep_padding: bool = False,
    clearances: Sequence[float] = (0.127,),
    inflation: float = 0.030,
    cfc: Union[None, int, str] = None,
    v0: Optional[float] = None,
    remove_bias: bool = False,
    fire_at: Optional[float] = None,
    occupant: str = "unbelted",
) -> List[Union[Evaluation, InputError]]:
    """Evaluate every pulse file under `paths`, in parallel, as `rttf-sim batch`.

    paths: files and folders; folders are walked as `rttf-sim batch` walks
        them (`.csv`, `.tsv`, `.mme`, `.ev5`, `.zip` and NHTSA `vNNNNNtsv.CCC`
        files; an ISO-MME or EV5 test folder read through its header;
        symlink loops reported, never followed twice).
    jobs: worker threads (None: every core). The GIL is released while the
        files are read and evaluated.
    channel, keep_padding: as for `read` (`--channel`, `--keep-padding`),
        for every file.
    vehicle: as for `read`, a number from 1; or "all": each vehicle of a
        test is its own result (`--vehicle all`).
    The other options are `evaluate`'s.

    Returns one item per result (one per file, or per vehicle with
    vehicle="all"; and one per path that could not be walked), in path
    order: an `Evaluation`, or the `InputError` of a file that failed (not
    raised: one bad file never loses the rest). Raises `ConfigError` for
    bad options.
    """
    if isinstance(paths, (str, bytes, os.PathLike)):
        paths = [paths]
    plan = _rttf.eval_plan(
        list(clearances), inflation, cfc, v0, remove_bias, fire_at, occupant, channel, vehicle, keep_padding
    )
    items = _rttf.batch([os.fspath(p) for p in paths], jobs, plan)
    return [Evaluation(i) if isinstance(i, _rttf.NativeEvaluation) else i for i in items]


# The longest "Command:" line a page shows (as the CLI's pages).
_COMMAND_CHARS = 400


def _call_text(name: str, first: Any, options: Dict[str, Any], defaults: Dict[str, Any]) -> str:
    """The call `rttf.NAME(first, k=v, ...)` as a page's head names it: the
    options that differ from their defaults, cut as the CLI cuts a long
    command line."""
    given = [f"{k}={v!r}" for k, v in options.items() if k not in defaults or defaults[k] != v]
    text = f"rttf.{name}({', '.join([repr(first), *given])})"
    if len(text) <= _COMMAND_CHARS:
        return text
    return f"{text[:_COMMAND_CHARS]} … ({len(text)} characters in all)"


class Calibration(NamedTuple):
    """What `rttf.calibrate` chose: the algorithm's specification (as
    `algorithm=` and `rttf-sim --algorithm` read it back), its name, its
    parameters (SI), the settings searched, the event runs, and its
    scorecard (whose `to_html` page shows the search, as `rttf-sim
    calibrate --html`)."""

    algorithm: str
    name: str
    params: Dict[str, float]
    settings: int
    runs: int
    scorecard: Scorecard

    def to_html(self, path: Optional[PathLike] = None) -> str:
        """The calibration's review page (`Scorecard.to_html` of its
        scorecard): the page `rttf-sim calibrate --html` writes."""
        return self.scorecard.to_html(path)


def _perturb_list(perturb: Union[None, str, Sequence[str]]) -> List[str]:
    if perturb is None:
        return []
    if isinstance(perturb, str):
        return [perturb]
    return list(perturb)


def score(
    matrix: PathLike,
    *,
    algorithm: Union[None, str, FireAlgorithm] = "combined",
    perturb: Union[None, str, Sequence[str]] = None,
    no_fire_below: Optional[float] = None,
    must_fire_above: Optional[float] = None,
    clearance: float = 0.127,
    inflation: float = 0.030,
    cfc: Union[None, int, str] = None,
    tolerance: float = 0.0,
    occupant: str = "unbelted",
) -> Scorecard:
    """Judge the fire times of an algorithm over a test matrix, as `rttf-sim score`.

    matrix: a matrix CSV (`file,impact_speed_mps,...`; `rttf-sim matrix`
        writes the standard one).
    algorithm: a built-in's specification, `"name"` or `"name:k=v,..."`
        (`"combined"`, `"window:window=10ms,threshold=1.2m/s"`; values with
        units or plain SI); or any object with `reset()` and `decide(inp) ->
        bool` (a fire algorithm written in Python: `inp` has `step`, `t`,
        `period`, `decel`, `dv`, `travel`, `event`, `degraded`, SI); or None
        for the matrix's `fire_s` column. A Python algorithm is latched per
        event by the same core `Sensor` as the built-ins (reset before each
        event, consulted until it first fires) and runs on one thread.
    perturb: perturbation specifications (`"gain=0.9,1.1"`, `"noise=2g"`,
        `"standard"`, ...; the `--perturb` syntax): each event is run under
        each and scored on its worst case.
    no_fire_below, must_fire_above: speed rules (m/s) classing the events
        the matrix does not class.
    clearance, inflation: for the RTTF, m and s. cfc: filter first.
    tolerance: on-time tolerance, s.
    occupant: whose requirement each event is judged by: `evaluate`'s
        `occupant=` ("unbelted", "belted:slack=5mm,frequency=7.8Hz",
        "dummy:driver", ...; `--occupant`).

    Returns a `Scorecard` (`.events`, `.summary`, `.to_pandas()`) equal to
    `rttf-sim score --format json`, and `.to_html(path)`, the page of
    `rttf-sim score --html`. Raises `InputError` for a matrix or event file
    that cannot be read, `ConfigError` for bad options, and whatever a
    Python algorithm raised.
    """
    options = _score_options(perturb, no_fire_below, must_fire_above, clearance, inflation, cfc, tolerance, occupant)
    shown = algorithm if algorithm is None or isinstance(algorithm, str) else _Shown(type(algorithm).__name__ + "()")
    native = _rttf.score_matrix(
        os.fspath(matrix),
        algorithm,
        _perturb_list(perturb),
        no_fire_below,
        must_fire_above,
        clearance,
        inflation,
        cfc,
        tolerance,
        occupant,
    )
    return Scorecard(native, _call_text("score", os.fspath(matrix), {"algorithm": shown, **options}, _SCORE_DEFAULTS))


class _Shown:
    """A value shown in a call's text as written (a Python algorithm's
    class)."""

    def __init__(self, text: str) -> None:
        self.text = text

    def __repr__(self) -> str:
        return self.text


_SCORE_DEFAULTS: Dict[str, Any] = {
    "algorithm": "combined",
    "perturb": None,
    "no_fire_below": None,
    "must_fire_above": None,
    "clearance": 0.127,
    "inflation": 0.030,
    "cfc": None,
    "tolerance": 0.0,
    "occupant": "unbelted",
}


def _score_options(
    perturb: Any,
    no_fire_below: Any,
    must_fire_above: Any,
    clearance: Any,
    inflation: Any,
    cfc: Any,
    tolerance: Any,
    occupant: Any,
) -> Dict[str, Any]:
    return {
        "perturb": perturb,
        "no_fire_below": no_fire_below,
        "must_fire_above": must_fire_above,
        "clearance": clearance,
        "inflation": inflation,
        "cfc": cfc,
        "tolerance": tolerance,
        "occupant": occupant,
    }


def calibrate(
    matrix: PathLike,
    *,
    algorithm: str,
    perturb: Union[None, str, Sequence[str]] = None,
    no_fire_below: Optional[float] = None,
    must_fire_above: Optional[float] = None,
    clearance: float = 0.127,
    inflation: float = 0.030,
    cfc: Union[None, int, str] = None,
    tolerance: float = 0.0,
    occupant: str = "unbelted",
) -> Calibration:
    """Choose a built-in algorithm's thresholds over a matrix, as `rttf-sim calibrate`.

    algorithm: the built-in (`"window"`, `"combined:start=5ms"`, ...): its
        kind, and the values of what is not calibrated. The other options
        are `score`'s.

    Returns a `Calibration` (`algorithm` specification, `name`, `params`,
    `settings`, `runs`, `scorecard`; `.to_html(path)`, the page of
    `rttf-sim calibrate --html`, with the search).
    """
    options = _score_options(perturb, no_fire_below, must_fire_above, clearance, inflation, cfc, tolerance, occupant)
    command = _call_text("calibrate", os.fspath(matrix), {"algorithm": algorithm, **options}, _SCORE_DEFAULTS)
    spec, name, params, settings, runs, native = _rttf.calibrate_matrix(
        os.fspath(matrix),
        algorithm,
        _perturb_list(perturb),
        no_fire_below,
        must_fire_above,
        clearance,
        inflation,
        cfc,
        tolerance,
        occupant,
    )
    return Calibration(spec, name, dict(params), settings, runs, Scorecard(native, command))


_REPORT_DEFAULTS: Dict[str, Any] = {
    "clearances": (0.127,),
    "inflation": 0.030,
    "cfc": None,
    "v0": None,
    "remove_bias": False,
    "fire_at": None,
    "occupant": "unbelted",
    "channel": None,
    "vehicle": 1,
    "keep_padding": False,
}


class _Item:
    """A report's item as its call's text shows it."""

    def __init__(self, item: Any) -> None:
        self.item = item

    def __repr__(self) -> str:
        if isinstance(self.item, Pulse):
            return f"<Pulse {self.item.file!r} {self.item.channel!r}>"
        return repr(self.item)


def report(
    items: Union[PathLike, Pulse, Scorecard, Calibration, Iterable[Union[PathLike, Pulse]]],
    out: Optional[PathLike] = None,
    *,
    clearances: Sequence[float] = (0.127,),
    inflation: float = 0.030,
    cfc: Union[None, int, str] = None,
    v0: Optional[float] = None,
    remove_bias: bool = False,
    fire_at: Optional[float] = None,
    occupant: str = "unbelted",
    channel: Optional[str] = None,
    vehicle: Union[int, str] = 1,
    keep_padding: bool = False,
) -> str:
    """Write the HTML review report, as `rttf-sim report` (or `score --html`).

    One self-contained page (inline CSS and SVG, no script, no external
    reference) that prints to PDF: per test its provenance, the summary with
    units, the data-quality flags, the RTTF per clearance with the closed
    forms and the occupant contact, and the plots. It is made by the same
    library functions as the CLI's page; only the "Command:" line in its
    head differs (it names this call).

    items: a path or a `Pulse`, or a sequence of them (one section each, in
        order; a path with vehicle="all" gives one per vehicle). A `Pulse`
        read by `rttf.read` is compared with its test's redundant channel,
        as the file would be. Or a `Scorecard` (from `rttf.score`) or a
        `Calibration` (from `rttf.calibrate`): its page, as
        `Scorecard.to_html` (the evaluation options are then not taken).
    out: the page to write (UTF-8); None: return the HTML text instead.
    channel, vehicle, keep_padding: how each path is read, as for `read`
        and `batch` (vehicle "all": each vehicle its own section).
    The other options are `evaluate`'s.

    Returns the path written, as a string, or the HTML text. A file that
    cannot be read or evaluated is a section naming its error, the file and
    the line (every other item is still reported), and a `RuntimeWarning`
    names it (where `rttf-sim report` exits with status 2). Raises
    `ConfigError` for bad options.
    """
    options: Dict[str, Any] = {
        "clearances": tuple(clearances),
        "inflation": inflation,
        "cfc": cfc,
        "v0": v0,
        "remove_bias": remove_bias,
        "fire_at": fire_at,
        "occupant": occupant,
        "channel": channel,
        "vehicle": vehicle,
        "keep_padding": keep_padding,
    }
    if isinstance(items, (Scorecard, Calibration)):
        given = [k for k, v in options.items() if _REPORT_DEFAULTS[k] != v]
        if given:
            raise ConfigError(
                f"report of a scorecard: {', '.join(given)} not taken (a scorecard's page shows the options it was scored with)"
            )
        return items.to_html(out)
    if isinstance(items, (str, bytes, os.PathLike, Pulse)):
        items = [items]
    listed = [i if isinstance(i, Pulse) else os.fspath(i) for i in items]
    shown = [_Item(i) for i in listed]
    command = _call_text("report", shown if len(shown) != 1 else shown[0], options, _REPORT_DEFAULTS)
    plan = _rttf.eval_plan(
        list(clearances), inflation, cfc, v0, remove_bias, fire_at, occupant, channel, vehicle, keep_padding
    )
    html, failed = _rttf.report_page(listed, command, plan)
    if failed:
        warnings.warn(
            f"rttf.report: {len(failed)} could not be evaluated (each is a section of the page): "
            + "; ".join(error for _, error in failed),
            RuntimeWarning,
            stacklevel=2,
        )
    return write_page(html, out)


def identify_occupant(
    path: PathLike,
    *,
    seat: str = "driver",
    segment: str = "chest",
    until: Optional[float] = None,
    fit_damping: bool = False,
    clearances: Sequence[float] = (0.127,),
    inflation: float = 0.030,
    v0: Optional[float] = None,
) -> Dict[str, Any]:
    """Identify a test's dummy as the restrained occupant, as `rttf-sim occupant`.

    The dummy's measured travel relative to the vehicle (its segment's x
    acceleration less the vehicle pulse's, integrated twice) is fitted by
    the core's belted occupant (docs/method.md section 5.1): its slack and
    natural frequency, and the damping ratio with `fit_damping`.

    path: the crash test (EV5 or ISO-MME: its header, folder or zip).
    seat: "driver" or "passenger". segment: "chest", "pelvis" or "head".
    until: end of the fit window, s from time zero (None: the first of the
        measured travel's maximum and 0.1 s).
    fit_damping: fit the damping ratio too (else it is 0).
    clearances: m (1 to 8); inflation: s; as for `evaluate`.
    v0: impact speed, m/s, for the ridedown efficiency (None: the file's).

    Returns a dict equal to the JSON line `rttf-sim occupant FILE --format
    json` prints (`slack_m`, `frequency_hz`, `damping`, their standard
    errors, `rms_m`, `clearances` with the measured, model and free-flight
    times, the peak decelerations, `ridedown_efficiency`, `warnings`, ...;
    SI). Its restraint is the occupant `occupant="dummy:SEAT:SEGMENT"`
    evaluates with; as a spec for `rttf.Evaluator`:
    `f"belted:slack={r['slack_m']}m,frequency={r['frequency_hz']}Hz,damping={r['damping']}"`.

    Raises `ConfigError` for a seat, segment or criterion not understood,
    `InputError` (the CLI's message) for a test with no such dummy, a window
    outside the record, or a fit that does not converge.
    """
    line = _rttf.identify_occupant(
        os.fspath(path), seat, segment, until, fit_damping, list(clearances), inflation, v0
    )
    result: Dict[str, Any] = json.loads(line)
    return result
