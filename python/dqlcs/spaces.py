"""Action and observation spaces with Gymnasium's methods, for when gymnasium is not installed.

With gymnasium importable, dqlcs.Env uses gymnasium.spaces.Discrete and MultiBinary instead;
these offer the same methods (sample, contains, seed, n, shape, dtype) on numpy alone.
"""
import numpy as np


class Standalone:
    """What gymnasium's Env and VectorEnv both give an environment (no render mode or spec of its
    own, unwrapped itself, closed at the end of a with-block), for when gymnasium is not installed."""
    render_mode = None
    spec = None

    @property
    def unwrapped(self):
        return self

    def __enter__(self):
        return self

    def __exit__(self, *args):
        self.close()
        return False


class Space:
    """The common part: a shape, a dtype and a seedable numpy generator for sample()."""

    def __init__(self, shape, dtype, seed=None):
        self._shape = tuple(shape)
        self.dtype = np.dtype(dtype)
        self._np_random = None
        if seed is not None:
            self.seed(seed)

    @property
    def shape(self):
        return self._shape

    @property
    def np_random(self):
        if self._np_random is None:
            self.seed()
        return self._np_random

    def seed(self, seed=None):
        """Seeds sample()'s generator; returns the seed list, as Gymnasium does."""
        self._np_random = np.random.default_rng(seed)
        return [seed]

    def __contains__(self, x):
        return self.contains(x)


class Discrete(Space):
    """The integers 0 .. n-1 (start = 0): a module's action strings."""

    def __init__(self, n, seed=None):
        if int(n) < 1:
            raise ValueError(f"Discrete needs n >= 1, not {n}")
        self.n = np.int64(n)
        self.start = np.int64(0)
        super().__init__((), np.int64, seed)

    def sample(self, mask=None):
        if mask is not None:
            allowed = np.flatnonzero(np.asarray(mask, dtype=np.int8))
            if allowed.size == 0:
                return self.start
            return np.int64(self.np_random.choice(allowed))
        return np.int64(self.np_random.integers(self.n))

    def contains(self, x):
        if isinstance(x, (int, np.integer)):
            v = int(x)
        elif isinstance(x, np.ndarray) and x.shape == () and np.issubdtype(x.dtype, np.integer):
            v = int(x)
        else:
            return False
        return 0 <= v < int(self.n)

    def __repr__(self):
        return f"Discrete({int(self.n)})"

    def __eq__(self, other):
        return isinstance(other, Discrete) and other.n == self.n


class MultiBinary(Space):
    """Arrays of n bits: a module's condition, the first input's bits leftmost."""

    def __init__(self, n, seed=None):
        self.n = int(n)
        super().__init__((self.n,), np.int8, seed)

    def sample(self, mask=None):
        bits = self.np_random.integers(0, 2, size=self.n, dtype=np.int8)
        if mask is not None:
            mask = np.asarray(mask, dtype=np.int8)
            bits = np.where(mask == 2, bits, mask).astype(np.int8)
        return bits

    def contains(self, x):
        if isinstance(x, (list, tuple)):
            x = np.asarray(x)
        return (isinstance(x, np.ndarray) and x.shape == self._shape and np.issubdtype(x.dtype, np.integer)
                and bool(np.all((x == 0) | (x == 1))))

    def __repr__(self):
        return f"MultiBinary({self.n})"

    def __eq__(self, other):
        return isinstance(other, MultiBinary) and other.n == self.n
