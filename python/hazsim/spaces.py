"""The spaces of hazsim's environments: Gymnasium's own (gymnasium.spaces) when Gymnasium is
importable, else small classes with the same interface — contains (and `in`), sample, seed,
shape, dtype, np_random — so code written against Gymnasium's spaces runs either way.
Gymnasium is not a dependency: Debian does not package it."""

from typing import Mapping, Optional, Sequence

import numpy as np


def seeded_generator(seed: Optional[int] = None):
    """numpy's PCG64 seeded from SeedSequence(seed), as Gymnasium seeds its generators: (the
    generator, the seed — or, without one, the entropy drawn from the operating system)."""
    sequence = np.random.SeedSequence(seed)
    return np.random.Generator(np.random.PCG64(sequence)), (seed if seed is not None else int(sequence.entropy))


try:  # pragma: no cover (which branch runs depends on the machine)
    import gymnasium
    from gymnasium.spaces import Box, Dict, Discrete, MultiBinary, MultiDiscrete, Space

    GYMNASIUM = True
except ImportError:
    gymnasium = None
    GYMNASIUM = False

    class Space:
        """A set of values with a seeded sampler (gymnasium.spaces.Space's interface)."""

        def __init__(self, shape: Optional[Sequence[int]] = None, dtype=None, seed=None):
            self._shape = None if shape is None else tuple(int(n) for n in shape)
            self.dtype = None if dtype is None else np.dtype(dtype)
            self._np_random = None
            if seed is not None:
                self.seed(seed)

        @property
        def shape(self):
            return self._shape

        @property
        def np_random(self) -> np.random.Generator:
            """The sampler's generator, seeded from the operating system's entropy on first use."""
            if self._np_random is None:
                self.seed()
            return self._np_random

        def seed(self, seed: Optional[int] = None) -> list:
            """Seeds the sampler (seeded_generator, as Gymnasium does)."""
            self._np_random, used = seeded_generator(seed)
            return [used]

        def contains(self, x) -> bool:
            raise NotImplementedError

        def __contains__(self, x) -> bool:
            return self.contains(x)

        def sample(self, mask=None):
            raise NotImplementedError

    class Discrete(Space):
        """{start, …, start + n − 1}, as numpy int64; sample(mask) draws among the 1s of an int8 mask."""

        def __init__(self, n: int, seed=None, start: int = 0):
            if int(n) <= 0:
                raise ValueError(f"Discrete needs n > 0, not {n}")
            self.n, self.start = np.int64(n), np.int64(start)
            super().__init__((), np.int64, seed)

        def sample(self, mask=None):
            if mask is None:
                return self.start + np.int64(self.np_random.integers(self.n))
            mask = np.asarray(mask)
            if mask.shape != (self.n,) or mask.dtype != np.int8:
                raise ValueError(f"a Discrete({self.n}) mask is an int8 array of shape ({self.n},)")
            allowed = np.flatnonzero(mask == 1)
            return self.start + (np.int64(self.np_random.choice(allowed)) if allowed.size else np.int64(0))

        def contains(self, x) -> bool:
            if isinstance(x, (int, np.integer)) and not isinstance(x, bool):
                value = np.int64(x)
            elif isinstance(x, np.ndarray) and np.issubdtype(x.dtype, np.integer) and x.shape == ():
                value = np.int64(x)
            else:
                return False
            return bool(self.start <= value < self.start + self.n)

        def __repr__(self):
            return f"Discrete({self.n})" if self.start == 0 else f"Discrete({self.n}, start={self.start})"

        def __eq__(self, other):
            return isinstance(other, Discrete) and (self.n, self.start) == (other.n, other.start)

    class Box(Space):
        """The box low ≤ x ≤ high of a shape and dtype (bounds broadcast to the shape)."""

        def __init__(self, low, high, shape: Optional[Sequence[int]] = None, dtype=np.float32, seed=None):
            dtype = np.dtype(dtype)
            shape = tuple(shape) if shape is not None else np.shape(low)
            self.low = np.full(shape, low, dtype=dtype)
            self.high = np.full(shape, high, dtype=dtype)
            super().__init__(shape, dtype, seed)

        def sample(self, mask=None):
            if np.issubdtype(self.dtype, np.integer):
                return self.np_random.integers(self.low, self.high, endpoint=True, size=self.shape).astype(self.dtype)
            return self.np_random.uniform(self.low, self.high, size=self.shape).astype(self.dtype)

        def contains(self, x) -> bool:
            if not isinstance(x, np.ndarray):
                try:
                    x = np.asarray(x, dtype=self.dtype)
                except (ValueError, TypeError):
                    return False
            return bool(np.can_cast(x.dtype, self.dtype) and x.shape == self.shape
                        and np.all(x >= self.low) and np.all(x <= self.high))

        def __repr__(self):
            return f"Box({self.low.min()}, {self.high.max()}, {self.shape}, {self.dtype})"

        def __eq__(self, other):
            return (isinstance(other, Box) and self.shape == other.shape and self.dtype == other.dtype
                    and np.array_equal(self.low, other.low) and np.array_equal(self.high, other.high))

    class MultiBinary(Space):
        """Arrays of 0s and 1s of a shape (int8)."""

        def __init__(self, n, seed=None):
            self.n = n
            super().__init__((n,) if np.isscalar(n) else tuple(n), np.int8, seed)

        def sample(self, mask=None):
            return self.np_random.integers(0, 2, size=self.shape, dtype=np.int8)

        def contains(self, x) -> bool:
            if isinstance(x, Sequence):
                x = np.array(x)
            return bool(isinstance(x, np.ndarray) and x.shape == self.shape and np.all((x == 0) | (x == 1)))

        def __repr__(self):
            return f"MultiBinary({self.n})"

        def __eq__(self, other):
            return isinstance(other, MultiBinary) and self.shape == other.shape

    class MultiDiscrete(Space):
        """Arrays whose entry i is in {0, …, nvec[i] − 1} (int64)."""

        def __init__(self, nvec, dtype=np.int64, seed=None):
            self.nvec = np.array(nvec, dtype=dtype)
            super().__init__(self.nvec.shape, dtype, seed)

        def sample(self, mask=None):
            return (self.np_random.random(self.nvec.shape) * self.nvec).astype(self.dtype)

        def contains(self, x) -> bool:
            if isinstance(x, Sequence):
                x = np.array(x)
            return bool(isinstance(x, np.ndarray) and x.shape == self.shape and x.dtype != object
                        and np.all(0 <= x) and np.all(x < self.nvec))

        def __repr__(self):
            return f"MultiDiscrete({self.nvec})"

        def __eq__(self, other):
            return isinstance(other, MultiDiscrete) and np.array_equal(self.nvec, other.nvec)

    class Dict(Space, Mapping):
        """A dict of named subspaces; seed(s) seeds them all from one stream, as Gymnasium does."""

        def __init__(self, spaces: Mapping, seed=None):
            self.spaces = dict(spaces)
            super().__init__(None, None, seed)

        def seed(self, seed: Optional[int] = None) -> list:
            seeds = super().seed(seed)
            for space in self.spaces.values():
                seeds += space.seed(int(self._np_random.integers(np.iinfo(np.int32).max)))
            return seeds

        def sample(self, mask=None):
            return {key: space.sample() for key, space in self.spaces.items()}

        def contains(self, x) -> bool:
            return isinstance(x, dict) and x.keys() == self.spaces.keys() and all(
                x[key] in space for key, space in self.spaces.items())

        def __getitem__(self, key):
            return self.spaces[key]

        def __iter__(self):
            return iter(self.spaces)

        def __len__(self):
            return len(self.spaces)

        def __repr__(self):
            return "Dict(" + ", ".join(f"{key!r}: {space}" for key, space in self.spaces.items()) + ")"

        def __eq__(self, other):
            return isinstance(other, Dict) and self.spaces == other.spaces


def mission_observation_space(vertices: int, step_cap: int, batch: Optional[int] = None) -> "Dict":
    """What a mission's observation holds (hazsim.Env's, or VectorEnv's with `batch` missions):
    current (the vertex index), step (arcs walked), beliefs (V × 5), survival ŝ (V), observed and
    just_observed (V flags)."""
    if batch is None:
        return Dict({
            "current": Discrete(vertices),
            "step": Box(0, step_cap, shape=(), dtype=np.int64),
            "beliefs": Box(0.0, 1.0, shape=(vertices, 5), dtype=np.float64),
            "survival": Box(0.0, 1.0, shape=(vertices,), dtype=np.float64),
            "observed": MultiBinary(vertices),
            "just_observed": MultiBinary(vertices),
        })
    return Dict({
        "current": MultiDiscrete([vertices] * batch),
        "step": Box(0, step_cap, shape=(batch,), dtype=np.int64),
        "beliefs": Box(0.0, 1.0, shape=(batch, vertices, 5), dtype=np.float64),
        "survival": Box(0.0, 1.0, shape=(batch, vertices), dtype=np.float64),
        "observed": MultiBinary((batch, vertices)),
        "just_observed": MultiBinary((batch, vertices)),
    })
