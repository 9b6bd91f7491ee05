"""Type stubs of the extension module (python/src/lib.rs). Tables are Arrow
IPC stream bytes; the second (or last) element of each result is the list of
parameter warnings."""

from typing import List, Optional, Tuple

#: (preset, config files, --set assignments, no_recorded_parameters, allow_recorded_files)
Sources = Tuple[str, List[str], List[str], bool, bool]

__version__: str

class GearnoiseError(ValueError):
    """Bad input or a failed run; the message is the CLI's one line."""

def analyze_json(
    preset: str, config: List[str], set: List[str], method: str, relative_to: Optional[str] = None
) -> Tuple[str, List[str]]: ...
def analyze_table(
    preset: str, config: List[str], set: List[str], method: str
) -> Tuple[bytes, List[str]]: ...
def sweep_table(
    over: List[str], preset: str, config: List[str], set: List[str], method: str, jobs: Optional[int] = None
) -> Tuple[bytes, str, List[str]]: ...
def compare_bag(
    bag: str,
    measured: str,
    sources: Sources,
    *,
    predicted: Optional[str] = None,
    replay: Optional[str] = None,
    unit: Optional[str] = None,
    sensitivity: Optional[float] = None,
    sample_rate: Optional[float] = None,
    predicted_sample_rate: Optional[float] = None,
    speed: Optional[str] = None,
    tacho_pulses: Optional[float] = None,
    tacho_sample_rate: Optional[float] = None,
    speed_unit: Optional[str] = None,
    torque: Optional[str] = None,
    harmonics: Optional[int] = None,
    revolutions: Optional[int] = None,
    max_speed_variation: Optional[float] = None,
    max_delay: Optional[float] = None,
    speed_bin: Optional[float] = None,
    torque_bin: Optional[float] = None,
    table: bool = True,
    json: bool = False,
) -> Tuple[Optional[bytes], Optional[str], List[str]]: ...
def compare_params(bag: str, replay: bool, sources: Sources) -> Tuple[Tuple[str, str], List[str]]: ...
def replay_bag(bag: str, out: Optional[str], sources: Sources) -> Tuple[str, bytes, List[str]]: ...
def read_bag(bag: str, topic: str) -> bytes: ...
def synthetic_bag(
    path: str,
    plateaus: List[Tuple[float, float, float]],
    set: List[str],
    measured_set: List[str],
    gains_db: List[Tuple[int, float]],
    delay: int,
    noise_fraction: float,
    seed: int,
    start_ns: int,
) -> int: ...
