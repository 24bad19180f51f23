"""numpy ufuncs called without their Python wrappers, for the step's hot path.

``clip(x, low, high)`` is the ufunc that ``np.clip`` (and ``ndarray.clip``) calls after its
argument handling: the same numbers, nan and signed zeros included (``np.minimum`` of
``np.maximum`` differs at ``-0.0``), at a fraction of the cost for small arrays.
"""

from __future__ import annotations

import numpy as np

try:  # numpy >= 2
    from numpy._core import umath as _umath
except ImportError:  # pragma: no cover - numpy 1.x
    from numpy.core import umath as _umath  # type: ignore[no-redef]

clip: np.ufunc = _umath.clip  # type: ignore[attr-defined]

__all__ = ["clip"]
