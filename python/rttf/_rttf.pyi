# Type stub of the extension module; the public API is typed in __init__.pyi.
from typing import Any, Dict, List, Optional, Tuple, Union, final

from . import ConfigError as ConfigError
from . import Evaluator as Evaluator
from . import InputError as InputError
from . import Pulse as Pulse
from . import SensingInput as SensingInput

__version__: str
_BELTED_CLEARANCE_KEYS: List[str]
__all__ = [
    "InputError",
    "ConfigError",
    "Pulse",
    "NativeEvaluation",
    "NativePlan",
    "NativeScorecard",
    "Evaluator",
    "SensingInput",
    "read",
    "eval_plan",
    "evaluate_pulse",
    "batch",
    "score_matrix",
    "calibrate_matrix",
    "report_page",
    "identify_occupant",
    "synth",
    "v2v",
    "_panic_for_test",
    "_BELTED_CLEARANCE_KEYS",
    "__version__",
]

@final
class NativeEvaluation:
    @property
    def json(self) -> str: ...
    def trace(self) -> Dict[str, Any]: ...

@final
class NativePlan: ...

@final
class NativeScorecard:
    @property
    def json(self) -> str: ...
    def html(self, command: str) -> str: ...

def read(path: str, *, channel: Optional[str] = None, vehicle: int = 1, keep_padding: bool = False) -> Pulse: ...
def eval_plan(
    clearances: List[float],
    inflation: float,
    cfc: Union[None, int, str],
    v0: Optional[float],
    remove_bias: bool,
    fire_at: Optional[float],
    occupant: str,
    channel: Optional[str],
    vehicle: Union[int, str],
    keep_padding: bool,
) -> NativePlan: ...
def evaluate_pulse(pulse: Pulse, plan: NativePlan) -> NativeEvaluation: ...
def batch(paths: List[str], jobs: Optional[int], plan: NativePlan) -> List[Union[NativeEvaluation, InputError]]: ...
def report_page(items: List[Union[str, Pulse]], command: str, plan: NativePlan) -> Tuple[str, List[Tuple[str, str]]]: ...
def score_matrix(
    matrix: str,
    algorithm: Any,
    perturb: List[str],
    no_fire_below: Optional[float],
    must_fire_above: Optional[float],
    clearance: float,
    inflation: float,
    cfc: Union[None, int, str],
    tolerance: float,
    occupant: str,
) -> NativeScorecard: ...
def calibrate_matrix(
    matrix: str,
    algorithm: str,
    perturb: List[str],
    no_fire_below: Optional[float],
    must_fire_above: Optional[float],
    clearance: float,
    inflation: float,
    cfc: Union[None, int, str],
    tolerance: float,
    occupant: str,
) -> Tuple[str, str, List[Tuple[str, float]], int, int, NativeScorecard]: ...
def identify_occupant(
    path: str,
    seat: str,
    segment: str,
    until: Optional[float],
    fit_damping: bool,
    clearances: List[float],
    inflation: float,
    v0: Optional[float],
) -> str: ...
def synth(
    model: str,
    *,
    v0: Optional[float] = None,
    delta_v: Optional[float] = None,
    crush: Optional[float] = None,
    duration: Optional[float] = None,
    tm: Optional[float] = None,
    damping: Optional[float] = None,
    frequency: Optional[float] = None,
    mass: Optional[float] = None,
    stiffness: Optional[float] = None,
    k1: Optional[float] = None,
    k2: Optional[float] = None,
    damper: Optional[float] = None,
    rate: float = 10000.0,
    pre: float = 0.0,
    post: float = 0.05,
    noise: Optional[float] = None,
    seed: int = 1,
) -> Pulse: ...
def v2v(
    masses: Tuple[float, float],
    closing_speed: float,
    barrier1: Optional[Tuple[float, float, float]],
    kelvin1: Optional[Tuple[float, float]],
    barrier2: Optional[Tuple[float, float, float]],
    kelvin2: Optional[Tuple[float, float]],
    clearances: List[float],
    inflation: float,
) -> str: ...
def _panic_for_test() -> None: ...
