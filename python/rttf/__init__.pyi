# Type stub of the whole public API of `rttf` (the package re-exports the
# extension module `rttf._rttf` and adds pure-Python views).
import os
from typing import Any, Dict, Iterable, List, NamedTuple, Optional, Protocol, Sequence, Tuple, Union, final

import numpy as np
import numpy.typing as npt

from . import models as models

__version__: str
__all__ = [
    "Calibration",
    "ConfigError",
    "Evaluation",
    "Evaluator",
    "FireAlgorithm",
    "InputError",
    "Pulse",
    "Record",
    "Scorecard",
    "SensingInput",
    "batch",
    "calibrate",
    "evaluate",
    "identify_occupant",
    "models",
    "read",
    "report",
    "score",
]

_PathLike = Union[str, os.PathLike[str]]
_FloatArray = npt.NDArray[np.float64]
_ArrayLike = npt.ArrayLike

class InputError(Exception):
    """A file that cannot be read or evaluated; the message is the CLI's."""

    path: str
    line: Optional[int]

class ConfigError(ValueError):
    """An option out of range or not understood."""

@final
class Pulse:
    """One acceleration channel, m/s^2, SAE J211 sign (read-only)."""

    @staticmethod
    def from_arrays(
        t: _ArrayLike,
        accel: _ArrayLike,
        *,
        unit: str = "g",
        sign: str = "j211",
        v0: Optional[float] = None,
        channel: Optional[str] = None,
        file: str = "<arrays>",
    ) -> Pulse: ...
    @property
    def t(self) -> _FloatArray: ...
    @property
    def accel_mps2(self) -> _FloatArray: ...
    @property
    def v0_mps(self) -> Optional[float]: ...
    @property
    def sample_rate_hz(self) -> float: ...
    @property
    def sample_period_s(self) -> float: ...
    @property
    def channel(self) -> str: ...
    @property
    def channel_description(self) -> Optional[str]: ...
    @property
    def channel_place(self) -> Optional[str]: ...
    @property
    def vehicle(self) -> Optional[int]: ...
    @property
    def file(self) -> str: ...
    @property
    def static_crush_m(self) -> Optional[float]: ...
    @property
    def recorded_unit(self) -> str: ...
    @property
    def warnings(self) -> List[str]: ...
    @property
    def meta(self) -> Dict[str, str]: ...
    def __len__(self) -> int: ...

class Record:
    """Read-only attribute view of a dictionary (nested ones too)."""

    def __init__(self, data: Dict[str, Any]) -> None: ...
    def __getattr__(self, name: str) -> Any: ...
    def to_dict(self) -> Dict[str, Any]: ...

class _ModelEstimate(Record):
    t_clearance_s: Optional[float]
    rttf_s: Optional[float]
    difference_s: Optional[float]

class _ClosedForm(Record):
    sine: _ModelEstimate
    esw: _ModelEstimate

class _Clearance(Record):
    clearance_m: float
    t_clearance_s: Optional[float]
    rttf_s: Optional[float]
    rttf_known_step: Optional[int]
    fire_required_step: Optional[int]
    fire_required_s: Optional[float]
    margin_s: Optional[float]
    v_contact_mps: Optional[float]
    v_contact_ratio: Optional[float]
    clearance_crush_ratio: Optional[float]
    closed_form: _ClosedForm
    # The belted occupant's (None when unbelted).
    t_belted_s: Optional[float]
    rttf_belted_s: Optional[float]
    rttf_belted_known_step: Optional[int]
    margin_belted_s: Optional[float]
    contact_velocity_mps: Optional[float]

class _Occupant(Record):
    model: str
    slack_m: Optional[float]
    frequency_hz: float
    damping: float
    t_contact_s: Optional[float]
    peak_decel_mps2: float
    t_peak_s: float
    ridedown_efficiency: Optional[float]

class _Faults(Record):
    nan: int
    infinite: int
    saturated: int
    gaps: int
    missing_samples: int

class Evaluation(Record):
    """The evaluation of one pulse: `to_dict()` is `rttf-sim evaluate --format json`."""

    file: str
    channel: str
    channel_description: Optional[str]
    channel_place: Optional[str]
    vehicle: Optional[int]
    samples: int
    sample_rate_hz: float
    t_first_s: float
    t_last_s: float
    filter: str
    v0_mps: float
    v0_source: str
    delta_v_mps: float
    t_delta_v_s: float
    dynamic_crush_m: Optional[float]
    t_dynamic_crush_s: Optional[float]
    t_centroid_s: Optional[float]
    centroid_ratio: Optional[float]
    olc_g: Optional[float]
    peak_decel_mps2: float
    t_peak_decel_s: float
    rebound_velocity_mps: float
    restitution: float
    mean_decel_mps2: Optional[float]
    static_crush_m: Optional[float]
    inflation_s: float
    fire_at_s: Optional[float]
    clearances: List[_Clearance]
    occupant: Optional[_Occupant]
    faults: _Faults
    degraded: bool
    warnings: List[str]
    def __init__(self, native: Any) -> None: ...
    def to_json(self) -> str: ...
    def trace(self) -> Dict[str, _FloatArray]: ...

@final
class SensingInput:
    """What a fire algorithm sees at one step (SI, deceleration positive)."""

    @property
    def step(self) -> int: ...
    @property
    def t(self) -> float: ...
    @property
    def period(self) -> float: ...
    @property
    def decel(self) -> float: ...
    @property
    def dv(self) -> float: ...
    @property
    def travel(self) -> float: ...
    @property
    def event(self) -> int: ...
    @property
    def degraded(self) -> bool: ...

class FireAlgorithm(Protocol):
    def reset(self) -> None: ...
    def decide(self, inp: SensingInput) -> bool: ...

@final
class Evaluator:
    """The streaming core (as in the firmware and the C API)."""

    def __new__(
        cls,
        *,
        sample_rate_hz: float,
        clearances: Sequence[float] = ...,
        inflation: float = 0.030,
        time_origin: str = "first_sample",
        sign: str = "j211",
        unit: str = "g",
        v0: Optional[float] = None,
        full_scale: Optional[float] = None,
        event_threshold: Optional[float] = None,
        debounce: float = 0.001,
        end_quiet: float = 0.020,
        max_event: float = 0.3,
        fire_gate: Optional[float] = None,
        occupant: Optional[str] = None,
    ) -> Evaluator: ...
    def step(self, accel: float) -> Dict[str, Any]: ...
    def step_block(self, samples: _ArrayLike) -> Dict[str, Any]: ...
    def report_gap(self, missing: int) -> Dict[str, Any]: ...
    def command_fire(self) -> bool: ...
    def reset(self) -> None: ...
    def sensing_input(self) -> Optional[Dict[str, Any]]: ...
    def status(self) -> Dict[str, Any]: ...

class Scorecard:
    """`rttf-sim score --format json` as Python objects."""

    events: List[Dict[str, Any]]
    summary: Dict[str, Any]
    def __init__(self, native: Any, command: str) -> None: ...
    @property
    def failed(self) -> bool: ...
    def to_json(self) -> str: ...
    def to_pandas(self) -> Any: ...
    def to_html(self, path: Optional[_PathLike] = None) -> str: ...

class Calibration(NamedTuple):
    algorithm: str
    name: str
    params: Dict[str, float]
    settings: int
    runs: int
    scorecard: Scorecard
    def to_html(self, path: Optional[_PathLike] = None) -> str: ...

def read(
    path: _PathLike, *, channel: Optional[str] = None, vehicle: int = 1, keep_padding: bool = False
) -> Pulse: ...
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
) -> Evaluation: ...
def batch(
    paths: Union[_PathLike, Iterable[_PathLike]],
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
) -> List[Union[Evaluation, InputError]]: ...
def score(
    matrix: _PathLike,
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
) -> Scorecard: ...
def calibrate(
    matrix: _PathLike,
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
) -> Calibration: ...
def report(
    items: Union[_PathLike, Pulse, Scorecard, Calibration, Iterable[Union[_PathLike, Pulse]]],
    out: Optional[_PathLike] = None,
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
) -> str: ...
def identify_occupant(
    path: _PathLike,
    *,
    seat: str = "driver",
    segment: str = "chest",
    until: Optional[float] = None,
    fit_damping: bool = False,
    clearances: Sequence[float] = (0.127,),
    inflation: float = 0.030,
    v0: Optional[float] = None,
) -> Dict[str, Any]: ...
