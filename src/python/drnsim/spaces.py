"""Observation and action spaces of drnsim.ParallelEnv (docs/python.md).

Small stand-ins for gymnasium's spaces, so that drnsim depends on NumPy only: each has
``shape`` and ``dtype``, ``sample()`` (after an optional ``seed(s)``) and ``contains(x)``;
``Discrete`` has ``n``, ``Box`` has ``low`` and ``high``, ``Dict`` maps names to spaces.
They convert to gymnasium spaces one for one (``Discrete(n)``, ``Box(low, high, shape,
dtype)``, ``Dict``) when a learner wants them.
"""

import numpy as np


class Space:
    """Base class: a shape, a dtype and a NumPy generator for ``sample()``."""

    def __init__(self, shape, dtype):
        self.shape = tuple(shape)
        self.dtype = np.dtype(dtype)
        self._rng = np.random.default_rng()

    def seed(self, seed=None):
        """Seeds ``sample()``; returns [seed]."""
        self._rng = np.random.default_rng(seed)
        return [seed]


class Discrete(Space):
    """The integers start, start + 1, ..., start + n - 1 (an action: 0 right, 1 left, 2 up,
    3 down)."""

    def __init__(self, n, start=0):
        super().__init__((), np.int64)
        self.n = int(n)
        self.start = int(start)

    def sample(self, mask=None):
        """A uniform element; with ``mask`` (n flags, e.g. an observation's action_mask), a
        uniform element among those whose flag is non-zero (``start`` when none is)."""
        if mask is None:
            return int(self.start + self._rng.integers(self.n))
        allowed = np.flatnonzero(np.asarray(mask))
        if allowed.size == 0:
            return self.start
        return int(self.start + allowed[self._rng.integers(allowed.size)])

    def contains(self, x):
        try:
            v = int(x)
        except (TypeError, ValueError):
            return False
        return v == x and self.start <= v < self.start + self.n

    def __repr__(self):
        return f"Discrete({self.n})" if self.start == 0 else f"Discrete({self.n}, start={self.start})"

    def __eq__(self, other):
        return isinstance(other, Discrete) and (self.n, self.start) == (other.n, other.start)


class Box(Space):
    """Arrays of ``shape`` and ``dtype`` with every entry in [low, high] (low/high: scalars or
    arrays of ``shape``; infinite bounds allowed for floats)."""

    def __init__(self, low, high, shape, dtype):
        super().__init__(shape, dtype)
        bound = np.int8 if self.dtype == np.bool_ else self.dtype
        self.low = np.broadcast_to(np.asarray(low, dtype=bound), self.shape).copy()
        self.high = np.broadcast_to(np.asarray(high, dtype=bound), self.shape).copy()

    def sample(self):
        """Uniform where both bounds are finite; low + Exp(1) / high − Exp(1) where one is;
        N(0, 1) where neither is (as gymnasium's Box)."""
        if self.dtype == np.bool_:
            return self._rng.integers(0, 2, size=self.shape).astype(np.bool_)
        if np.issubdtype(self.dtype, np.integer):
            return self._rng.integers(self.low, self.high, size=self.shape,
                                      endpoint=True).astype(self.dtype)
        lo_ok, hi_ok = np.isfinite(self.low), np.isfinite(self.high)
        x = self._rng.standard_normal(self.shape)
        e = self._rng.exponential(size=self.shape)
        u = self._rng.uniform(size=self.shape)
        x = np.where(lo_ok & ~hi_ok, np.where(lo_ok, self.low, 0) + e, x)
        x = np.where(~lo_ok & hi_ok, np.where(hi_ok, self.high, 0) - e, x)
        both = lo_ok & hi_ok
        span = np.where(both, self.high - np.where(lo_ok, self.low, 0), 0)
        x = np.where(both, np.where(lo_ok, self.low, 0) + u * span, x)
        return x.astype(self.dtype)

    def contains(self, x):
        a = np.asarray(x)
        if a.shape != self.shape:
            return False
        if self.dtype == np.bool_:
            return a.dtype == np.bool_
        if not np.can_cast(a.dtype, self.dtype, casting="same_kind"):
            return False
        return bool(np.all(a >= self.low) and np.all(a <= self.high))

    def __repr__(self):
        return f"Box(shape={self.shape}, dtype={self.dtype})"


class Dict(Space):
    """A mapping from names to spaces (an observation of drnsim.ParallelEnv)."""

    def __init__(self, spaces):
        super().__init__((), object)
        self.spaces = dict(spaces)

    def __getitem__(self, key):
        return self.spaces[key]

    def keys(self):
        return self.spaces.keys()

    def items(self):
        return self.spaces.items()

    def seed(self, seed=None):
        ss = np.random.SeedSequence(seed)
        for space, child in zip(self.spaces.values(), ss.spawn(len(self.spaces))):
            space.seed(child)
        return [seed]

    def sample(self):
        return {k: s.sample() for k, s in self.spaces.items()}

    def contains(self, x):
        return (isinstance(x, dict) and set(x) == set(self.spaces)
                and all(s.contains(x[k]) for k, s in self.spaces.items()))

    def __repr__(self):
        inner = ", ".join(f"{k!r}: {s!r}" for k, s in self.spaces.items())
        return f"Dict({{{inner}}})"
