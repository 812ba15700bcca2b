"""The two-sided coverage every claim interval is drawn at: 95%, unless a sequential look says otherwise.

A campaign that adds impact points until the paper's statements are decided reads the claims table after
every round. Read each time at 95%, a true null would be "decided" far more often than 5% of the time; the
group-sequential rule (analysis/sequential.py) instead gives each look its own, wider, coverage (a
repeated confidence interval: O'Brien-Fleming's first look of five is at 99.9999%). The claims' t
intervals, bootstrap percentiles, sign-test order statistics and Bonferroni bands all take their level
from here, so one `with at_coverage(level):` reads a whole claims table at a look's level, and every
other caller keeps the fixed-n 95%.
"""

from __future__ import annotations

import contextlib
import contextvars
import math
from collections.abc import Iterator

FIXED_N_COVERAGE = 0.95
_COVERAGE: contextvars.ContextVar[float] = contextvars.ContextVar("claims_coverage", default=FIXED_N_COVERAGE)


def coverage() -> float:
    """The two-sided coverage intervals are drawn at now (0.95 outside a sequential look)."""
    return _COVERAGE.get()


def upper_probability() -> float:
    """The upper quantile's probability of a two-sided interval at this coverage (0.975 at 95%)."""
    return 1.0 - (1.0 - coverage()) / 2.0


def tail_percentiles() -> tuple[float, float]:
    """The bootstrap's percentiles (0-100) at this coverage: (2.5, 97.5) at 95%."""
    tail = 100.0 * (1.0 - coverage()) / 2.0
    return tail, 100.0 - tail


def label() -> str:
    """How an interval at this coverage is named in a verdict's reason: '95%', '99.97%' (down to the
    first digit in which it misses 100%)."""
    value = 100.0 * coverage()
    if abs(value - round(value)) < 1e-9:
        return f"{round(value)}%"
    digits = max(1, -math.floor(math.log10(100.0 - value)))
    return f"{value:.{digits}f}%"


@contextlib.contextmanager
def at_coverage(level: float) -> Iterator[None]:
    """Draw every claim interval inside the block at two-sided coverage `level` (0 < level < 1)."""
    if not 0.0 < level < 1.0:
        raise ValueError(f"coverage must lie in (0, 1), got {level}")
    token = _COVERAGE.set(float(level))
    try:
        yield
    finally:
        _COVERAGE.reset(token)
