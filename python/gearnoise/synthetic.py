"""Known-answer comparison bags (the crate gearnoise-fixtures): fleets for
tests, benchmarks and ``examples/fleet.py``."""

from __future__ import annotations

import os
from typing import Iterable, Sequence, Tuple

from . import Params, _gearnoise, _sets

#: The measured stream of a synthetic bag, for ``compare(measured=...)``.
MEASURED = "/rig/accel:accel_px"


def write_bag(
    path: "os.PathLike[str] | str",
    plateaus: Iterable[Tuple[float, float, float]],
    *,
    set: Params = None,
    measured_set: Params = None,
    gains_db: Sequence[Tuple[int, float]] = (),
    delay_samples: int = 0,
    noise_fraction: float = 0.0,
    seed: int = 1,
    start_ns: int = 0,
) -> int:
    """Writes a comparison bag at ``path`` (a new directory).

    ``plateaus``: (speed rpm, torque N·m, length s) held in turn. The
    prediction ``/gearnoise/vibration`` is the model with the parameters
    ``set`` (recorded in the bag); the measured ``/rig/accel`` VibrationBlock
    stream (a_px, m/s²) is the model with ``set`` then ``measured_set`` (e.g.
    a stiffer bearing), mesh harmonic n scaled by ``gains_db`` (dB),
    ``delay_samples`` late, plus white noise of ``noise_fraction`` × its RMS.
    Every time is ``start_ns`` ns after the Unix epoch. Returns the number of
    messages written.
    """
    return _gearnoise.synthetic_bag(
        os.fspath(path),
        [(float(a), float(b), float(c)) for a, b, c in plateaus],
        _sets(set),
        _sets(measured_set),
        [(int(n), float(g)) for n, g in gains_db],
        int(delay_samples),
        float(noise_fraction),
        int(seed),
        int(start_ns),
    )
