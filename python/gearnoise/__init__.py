"""gearnoise from Python: the spur-gear noise model, comparisons of recorded
runs against the prediction, and fleet runs over Dask (``gearnoise.fleet``).

Every function calls the same Rust code as the ``gearnoise`` CLI (the crate
gearnoise-commands), with the GIL released while it computes, so results are
bit for bit those of ``gearnoise analyze|sweep|compare|replay --json`` and
``--parquet``. Tables are :class:`pyarrow.Table` with the columns, types and
units (field metadata key ``unit``) of ``docs/parquet.md``. Bad input raises
:class:`GearnoiseError` whose message is the CLI's one line; parameter
warnings are issued as :class:`GearnoiseWarning`.

Units: speeds in rpm, torques in N·m, frequencies in Hz, accelerations in
m/s² and bearing forces in N as single-sided peak amplitudes, sound pressure
levels in dB re 20 µPa, acceleration levels in dB re 1 µm/s² (rms), times in
s (timestamps: ns since the Unix epoch, UTC).
"""

from __future__ import annotations

import json
import os
import warnings
from typing import Any, Iterable, Mapping, Optional, Sequence, Union

import pyarrow as pa
import pyarrow.ipc

from . import _gearnoise
from ._gearnoise import GearnoiseError, __version__

__all__ = [
    "GearnoiseError",
    "GearnoiseWarning",
    "Params",
    "analyze",
    "analyze_table",
    "sweep",
    "sweep_report",
    "replay",
    "compare",
    "compare_report",
    "read_bag",
    "__version__",
]

PathLike = Union[str, "os.PathLike[str]"]
#: Parameters: a mapping of dotted names to values (``{"operating.speed_rpm":
#: 3000.0}``) or ``--set`` strings (``["operating.speed_rpm=3000"]``).
Params = Union[Mapping[str, Any], Iterable[str], None]


class GearnoiseWarning(UserWarning):
    """A parameter that does not apply to the chosen model (the CLI's
    ``gearnoise: warning:`` lines)."""


def _value(v: Any) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, float):
        return repr(v)  # round-trips: the same f64 as the CLI gets from the same text
    if isinstance(v, (list, tuple)):
        return "[" + ", ".join(_value(x) for x in v) + "]"
    return str(v)


def _sets(params: Params) -> list[str]:
    """``--set`` assignments of ``params``."""
    if params is None:
        return []
    if isinstance(params, str):
        return [params]
    if isinstance(params, Mapping):
        return [f"{k}={_value(v)}" for k, v in params.items()]
    return [str(p) for p in params]


def _paths(config: Union[PathLike, Sequence[PathLike], None]) -> list[str]:
    if config is None:
        return []
    if isinstance(config, (str, os.PathLike)):
        return [os.fspath(config)]
    return [os.fspath(c) for c in config]


def _warn(messages: Sequence[str]) -> None:
    for m in messages:
        warnings.warn(m, GearnoiseWarning, stacklevel=3)


def _recorded(options: dict) -> tuple:
    """Pops the parameter sources of a command on a bag out of ``options``."""
    return (
        options.pop("preset", "nasa-glenn"),
        _paths(options.pop("config", None)),
        _sets(options.pop("set", None)),
        bool(options.pop("no_recorded_parameters", False)),
        bool(options.pop("allow_recorded_files", False)),
    )


def _table(data: bytes) -> pa.Table:
    return pa.ipc.open_stream(pa.py_buffer(data)).read_all()


def analyze(
    params: Params = None,
    *,
    preset: str = "nasa-glenn",
    config: Union[PathLike, Sequence[PathLike], None] = None,
    method: str = "shooting",
    relative_to: Optional[str] = None,
) -> dict:
    """Periodic steady state of one operating point: ``gearnoise analyze --json``.

    ``params`` override the preset after the ``config`` files (as ``--set``);
    ``method`` is ``"shooting"`` or ``"transient"``; ``relative_to``
    ``"smooth"`` or ``"lti"`` adds level differences. Returns the JSON
    document of docs/analyze-json.md as a dict: per mesh harmonic the
    frequency (Hz), Δh/STE/DTE (µm), accelerations (m/s², single-sided peak),
    bearing forces (N, peak) and SPL (dB re 20 µPa).
    """
    text, w = _gearnoise.analyze_json(preset, _paths(config), _sets(params), method, relative_to)
    _warn(w)
    return json.loads(text)


def analyze_table(
    params: Params = None,
    *,
    preset: str = "nasa-glenn",
    config: Union[PathLike, Sequence[PathLike], None] = None,
    method: str = "shooting",
) -> pa.Table:
    """The table of ``gearnoise analyze --parquet``: one row per mesh harmonic
    (then per shaft order), units in the column names and field metadata."""
    data, w = _gearnoise.analyze_table(preset, _paths(config), _sets(params), method)
    _warn(w)
    return _table(data)


def _sweep(over, params, preset, config, method, jobs):
    over = [over] if isinstance(over, str) else list(over)
    data, text, w = _gearnoise.sweep_table(over, preset, _paths(config), _sets(params), method, jobs)
    _warn(w)
    return data, text


def sweep(
    over: Union[str, Sequence[str]],
    params: Params = None,
    *,
    preset: str = "nasa-glenn",
    config: Union[PathLike, Sequence[PathLike], None] = None,
    method: str = "shooting",
    jobs: Optional[int] = None,
) -> pa.Table:
    """Steady state over a 1-D or 2-D grid: ``gearnoise sweep --over ... --parquet``.

    ``over`` is ``"dotted.name=START:STOP:STEP"`` (STOP inclusive, in the
    parameter's unit, docs/parameters.md), or two of them (the first varies
    slowest). One row per grid point and mesh harmonic; a failed point is one
    row with its ``error``. Raises :class:`GearnoiseError` when every point fails.
    ``jobs``: worker threads (default: all cores).
    """
    return _table(_sweep(over, params, preset, config, method, jobs)[0])


def sweep_report(over: Union[str, Sequence[str]], params: Params = None, **options: Any) -> dict:
    """``gearnoise sweep --over ... --json`` as a dict (docs/sweep.md); the
    keyword options (``preset``, ``config``, ``method``, ``jobs``) of :func:`sweep`."""
    o = {"preset": "nasa-glenn", "config": None, "method": "shooting", "jobs": None, **options}
    return json.loads(_sweep(over, params, o["preset"], o["config"], o["method"], o["jobs"])[1])


def replay(
    bag: PathLike,
    out: Optional[PathLike] = None,
    set: Params = None,
    *,
    preset: str = "nasa-glenn",
    config: Union[PathLike, Sequence[PathLike], None] = None,
    no_recorded_parameters: bool = False,
    allow_recorded_files: bool = False,
) -> dict:
    """The model on a recorded run's inputs: ``gearnoise replay BAG -o OUT``.

    With ``out`` a new bag directory (must not exist) receives the inputs and
    the fresh outputs. The parameters are the bag's recorded set, then
    ``config``, then ``set`` (``--set`` strings or a mapping). Returns a
    summary: ``input_messages``, ``inputs`` (per topic), ``seconds`` (s of
    recording), ``wall_s`` (s), ``blocks``, ``harmonics`` (reports),
    ``comparisons``, ``measured_topic``, ``rejected``, ``parameters`` (where
    they came from), ``params_hash``, ``notes`` (the CLI's lines), ``bag``
    (``dir``, ``messages``) and ``table``: the harmonic reports as a
    :class:`pyarrow.Table` (``replay --parquet``).
    """
    sources = (preset, _paths(config), _sets(set), no_recorded_parameters, allow_recorded_files)
    text, data, w = _gearnoise.replay_bag(os.fspath(bag), None if out is None else os.fspath(out), sources)
    _warn(w)
    summary = json.loads(text)
    summary["table"] = _table(data)
    return summary


def _compare(bag: PathLike, measured: str, options: dict, table: bool, report: bool):
    options = dict(options)
    replay_field = options.pop("replay", None)
    if replay_field is True:
        replay_field = "accel_px"
    elif replay_field is False:
        replay_field = None
    sources = _recorded(options)
    data, text, w = _gearnoise.compare_bag(
        os.fspath(bag), measured, sources, replay=replay_field, table=table, json=report, **options
    )
    _warn(w)
    return data, text


def compare(bag: PathLike, measured: str, **options: Any) -> pa.Table:
    """A recorded run's measured stream against the prediction:
    ``gearnoise compare BAG --measured TOPIC:FIELD --parquet``.

    ``measured`` is ``"TOPIC:FIELD"``. ``options`` are the CLI's flags with
    ``_`` for ``-``: ``predicted`` (TOPIC:FIELD), ``replay`` (True or the
    VibrationBlock field: predict by replaying the model), ``unit`` (``m/s2``
    or ``g``), ``sensitivity`` (recorded units per unit), ``sample_rate``,
    ``predicted_sample_rate``, ``tacho_sample_rate`` (Hz), ``speed`` /
    ``torque`` (TOPIC:FIELD; torque ``"none"``), ``tacho_pulses``,
    ``speed_unit`` (``rpm``, ``rad/s``, ``hz``), ``harmonics``,
    ``revolutions`` (per window), ``max_speed_variation`` ((max−min)/mean),
    ``max_delay`` (±s), ``speed_bin`` (rpm), ``torque_bin`` (N·m), and the
    parameter sources ``set``, ``config``, ``preset``,
    ``no_recorded_parameters``, ``allow_recorded_files``.

    One row per (scope: run/segment/window, mesh harmonic): measured and
    predicted levels in dB re 1 µm/s² (rms), their difference (dB), with the
    provenance columns (bag path and start time, params hash and text).
    """
    return _table(_compare(bag, measured, options, True, False)[0])


def compare_report(bag: PathLike, measured: str, **options: Any) -> dict:
    """``gearnoise compare BAG --measured TOPIC:FIELD --json`` as a dict
    (docs/compare-json.md); the options of :func:`compare`."""
    return json.loads(_compare(bag, measured, options, False, True)[1])


def read_bag(bag: PathLike, topic: str) -> pa.Table:
    """A recorded topic of a bag (directory or ``.mcap``) as a table.

    A ``gearnoise_msgs/msg/VibrationBlock`` topic: one row per sample
    (``block``, ``sample``, ``log_time``, ``time`` = stamp + k / sample rate,
    ``sample_rate_hz``, speed (rpm), torque (N·m), accelerations (m/s²),
    bearing forces (N), ``dte_um`` (µm); null where a block left an array
    empty). A ``HarmonicSpl`` topic: one row per (report, harmonic), levels in
    dB re 20 µPa (−∞ as null). ``"TOPIC:FIELD"`` of any message type (a
    measured accelerometer stream, as ``compare --measured`` reads it): one
    row per sample, ``message``, ``sample``, ``time``, ``value`` as recorded.
    """
    return _table(_gearnoise.read_bag(os.fspath(bag), topic))
