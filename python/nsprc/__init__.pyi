# Type stubs of `import nsprc`, for editors and type checkers. The analyses' keyword options are
# the library's field lists; tests/python/test_stubs.py checks that these say the same.

from os import PathLike
from typing import Any, Callable, Mapping, Sequence

import numpy as np
import numpy.typing as npt

from . import plot as plot

__version__: str

Array = npt.NDArray[np.float64]
Progress = bool | Callable[[int, int], object] | None
Path = str | PathLike[str]
Tolerance = float | Mapping[str, float]

class InputError(ValueError): ...
class OutputError(OSError): ...

class Model:
    name: str
    title: str
    time_unit: str
    file: str
    states: list[dict[str, Any]]
    parameters: list[dict[str, Any]]
    choices: list[dict[str, Any]]
    surfaces: list[dict[str, Any]]
    walls: list[str]
    plot_panels: list[list[str]]
    initial_state: Array
    def __getitem__(self, name: str) -> float | str: ...
    def __setitem__(self, name: str, value: float | str) -> None: ...
    def copy(self) -> Model: ...
    def field(self, x: npt.ArrayLike) -> Array: ...
    def jacobian(self, x: npt.ArrayLike) -> Array: ...

class Cycle:
    ok: bool
    status: str
    message: str
    period: float
    x0: Array
    multipliers: npt.NDArray[np.complex128]
    monodromy: Array
    t: Array
    x: Array
    trivial_multiplier_error: float
    swept_trivial_multiplier_error: float
    closure_residual: float
    newton_iterations: int
    transient_periods: int
    counters: dict[str, int]
    seconds: float

class Iprc:
    ok: bool
    status: str
    message: str
    t: Array
    z: Array
    event: npt.NDArray[np.int32]
    z0: Array
    max_normalization_error: float
    periodicity_error: float
    eigenvector_error: float
    warning: str
    max_sliding_constraint: float
    seconds: float

class BruteForceIprc:
    status: str
    t: Array
    z: Array
    sample_status: list[str]
    side: npt.NDArray[np.int32]
    settled: npt.NDArray[np.bool_]
    eps: Array
    simulations: int
    periods_integrated: float
    threads: int
    interrupted: bool
    phases_done: int
    unsettled: int
    failed: int
    unperturbed_failed: int
    first_failure: str
    counters: dict[str, int]
    seconds: float

class RunRecord:
    command: str
    ok: bool
    status: str
    message: str
    model: Model
    seconds: float
    files: list[str]
    out: str | None
    options: dict[str, Any]
    def report(self) -> str: ...
    def brief(self) -> str: ...
    def to_dict(self) -> dict[str, Any]: ...

class SimulateRun(RunRecord):
    t: Array
    x: Array
    events: list[dict[str, Any]]
    t_end: float
    final_state: Array
    phase_times: Array
    last_period: float | None
    counters: dict[str, int]
    def to_pandas(self) -> Any: ...

class CycleRun(RunRecord):
    cycle: Cycle
    events: list[dict[str, Any]]
    period: float
    multipliers: npt.NDArray[np.complex128]
    x0: Array
    t: Array
    x: Array
    def to_pandas(self) -> Any: ...

class IprcRun(RunRecord):
    cycle: Cycle
    iprc: Iprc
    events: list[dict[str, Any]]
    t: Array
    z: Array
    phase: Array
    event: npt.NDArray[np.int32]
    period: float
    def __call__(self, t: npt.ArrayLike) -> Array: ...
    def to_pandas(self) -> Any: ...

class BruteForceRun(RunRecord):
    cycle: Cycle
    bruteforce: BruteForceIprc
    period: float
    t: Array
    phase: Array
    z: Array
    sample_status: list[str]
    simulations: int
    threads: int
    interrupted: bool
    def to_pandas(self) -> Any: ...

class CompareRun(RunRecord):
    cycle: Cycle
    adjoint: Iprc
    bruteforce: BruteForceIprc
    adjoint_at_phases: Array
    agreement: list[dict[str, Any]]
    worst: float
    event_window: float
    phases_compared: int
    phases_near_events: int
    times: dict[str, float]
    period: float
    def to_pandas(self) -> Any: ...

class SensitivityRun(RunRecord):
    cycle: Cycle
    iprc: Iprc
    table: list[dict[str, Any]]
    dT_dp: dict[str, float]
    isrc: dict[str, dict[str, Any]]
    period: float
    def to_pandas(self) -> Any: ...

class SweepRun(RunRecord):
    parameters: list[str]
    axes: dict[str, Array]
    point_index: npt.NDArray[np.int32]
    values: Array
    point_status: list[str]
    point_message: list[str]
    period: Array
    multipliers: npt.NDArray[np.complex128]
    max_multiplier: Array
    trivial_multiplier_error: Array
    max_normalization_error: Array
    rhythm: list[str]
    rhythm_events: list[str]
    rhythm_period: Array
    observed: npt.NDArray[np.bool_]
    same_rhythm: list[str]
    point_seconds: Array
    reference: dict[str, Any]
    threads: int
    interrupted: bool
    counters: dict[str, int]
    def iprc(self, point: int) -> Iprc | None: ...
    def __len__(self) -> int: ...
    def to_pandas(self) -> Any: ...

class CouplingRun(RunRecord):
    lags: Array
    instances: list[dict[str, Any]]
    terms: dict[str, dict[str, Any]]
    pairs: list[dict[str, Any]]
    checks: list[dict[str, Any]]
    lag_sensitivities: list[dict[str, Any]]
    pairs_are_network: bool
    network_locks: list[dict[str, Any]]
    network_locks_done: bool
    network_lock_starts: tuple[int, int]
    warning: str
    def to_pandas(self) -> Any: ...

class BenchRun(RunRecord):
    cycle: Cycle
    timings: dict[str, Any]

def models() -> list[str]: ...
def load(model: Path, params: Path | None = None, **settings: float | str) -> Model: ...

def simulate(model: Model | Path, *, progress: Progress = None, out: Path | None = None,
             rtol: float = 1e-10, atol: Tolerance = 1e-10,
             t_end: float | None = None) -> SimulateRun: ...
def cycle(model: Model | Path, *, progress: Progress = None, out: Path | None = None,
          rtol: float = 1e-10, atol: Tolerance = 1e-10) -> CycleRun: ...
def iprc(model: Model | Path, *, progress: Progress = None, out: Path | None = None,
         rtol: float = 1e-10, atol: Tolerance = 1e-10, phases: int = 250) -> IprcRun: ...
def bruteforce(model: Model | Path, *, progress: Progress = None, out: Path | None = None,
               rtol: float = 1e-10, atol: Tolerance = 1e-10, phases: int = 250,
               eps: float = 0.01, settle: int = 10, central: bool = False,
               threads: int = 0) -> BruteForceRun: ...
def compare(model: Model | Path, *, progress: Progress = None, out: Path | None = None,
            rtol: float = 1e-10, atol: Tolerance = 1e-10, phases: int = 250, eps: float = 0.01,
            settle: int = 10, central: bool = False, threads: int = 0,
            event_window: float | None = None) -> CompareRun: ...
def sensitivity(model: Model | Path, params: str | Sequence[str] | None = None, *,
                progress: Progress = None, out: Path | None = None, rtol: float = 1e-10,
                atol: Tolerance = 1e-10, all: bool = False, check: bool = False,
                phases: int = 250) -> SensitivityRun: ...
def sweep(model: Model | Path,
          params: str | Sequence[str] | Mapping[str, npt.ArrayLike] | None = None, *,
          progress: Progress = None, out: Path | None = None, rtol: float = 1e-10,
          atol: Tolerance = 1e-10, phases: int = 250, threads: int = 0,
          shard: str | tuple[int, int] = '') -> SweepRun: ...
def sweep_merge(shards: Sequence[Path], *, progress: Progress = None,
                out: Path | None = None) -> SweepRun: ...
def coupling(model: Model | Path, *, progress: Progress = None, out: Path | None = None,
             rtol: float = 1e-10, atol: Tolerance = 1e-10, lags: int = 100, check: bool = False,
             check_strengths: float | Sequence[float] = [1.0, 0.5, 0.25],
             lag_params: str | Sequence[str] = [], threads: int = 0) -> CouplingRun: ...
def bench(model: Model | Path = "sns-hip", *, progress: Progress = None, out: Path | None = None,
          phases: int = 250, file: str = "", runs: int = 5,
          skip_bruteforce: bool = False) -> BenchRun: ...
