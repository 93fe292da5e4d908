"""Metropolis–Hastings samples of unit weight vectors w (‖w‖ = 1) under a log-density.

The belief over a part's weights is a set of samples on the unit sphere S^{d−1} with a uniform
prior (APReL, easy-active-learning). The proposal is w′ = normalise(w + σ·ε), ε ~ N(0, I), σ =
``STEP`` = 0.05: its density depends only on the angle between w and w′, so it is symmetric and
the acceptance ratio is the density ratio alone, min(1, p(w′)/p(w)).

``CHAINS`` chains run side by side (vectorised): every chain starts at ``start`` (the previous
posterior mean, or today's learner's estimate), burns in ``BURN_IN`` steps, then keeps one state
every ``THIN`` steps. Why these numbers: at σ = 0.05 a step moves ≈ 0.05·√d rad (0.3 rad in the
``rbf`` path part's 40 dimensions), so 200 steps let a chain forget a start ≈ 1 rad from the mode
under the bench's posteriors, and states 10 steps apart were nearly uncorrelated there; APReL
keeps 100 states of one chain (burn-in 200, thinning 20); 10 chains of 10 states give the same 100
samples in 300 vectorised steps instead of 2200 sequential ones, which keeps a question within a
second. Restarting from the previous mean after each update (not continuing the old chain) is
what users of APReL's sampler found needed: a chain left where a sharp likelihood put it sticks.

Example:
    >>> rng = np.random.default_rng(0)
    >>> pull = np.array([1.0, 0.0, 0.0])
    >>> samples = sample_sphere(lambda w: 20.0 * w @ pull, np.array([0.0, 1.0, 0.0]), rng)
    >>> samples.shape, bool(np.allclose(np.linalg.norm(samples, axis=1), 1.0))
    ((100, 3), True)
    >>> bool(samples.mean(axis=0)[0] > 0.8)   # the chains found the mode far from their start
    True
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from planner.arrays import FloatArray
from planner.exceptions import InvalidInputError

STEP = 0.05  # σ of the proposal (module doc)
BURN_IN = 200  # steps discarded per chain (module doc)
THIN = 10  # steps between kept states (module doc)
CHAINS = 10  # chains run side by side
N_SAMPLES = 100  # states kept in all


def sample_sphere(
    log_density: Callable[[FloatArray], FloatArray],
    start: FloatArray,
    rng: np.random.Generator,
    n_samples: int = N_SAMPLES,
    chains: int = CHAINS,
    burn_in: int = BURN_IN,
    thin: int = THIN,
    step: float = STEP,
) -> FloatArray:
    """``n_samples`` unit vectors (n_samples × d) from the density ∝ exp(log_density(w)) on the sphere.

    ``log_density`` maps a (chains × d) array of unit vectors to their (chains,) log-densities (up
    to a constant). ``start`` (d,) need not be unit length; a zero start begins at a random point.
    ``n_samples`` must be a multiple of ``chains``.
    """
    start = np.asarray(start, dtype=float)
    if start.ndim != 1 or start.size < 2 or not np.all(np.isfinite(start)):
        raise InvalidInputError("start", f"must be a finite vector of at least 2 numbers, got shape {start.shape}")
    if chains < 1 or n_samples < chains or n_samples % chains:
        raise InvalidInputError("n_samples", f"must be a positive multiple of chains = {chains}, got {n_samples}")
    norm = float(np.linalg.norm(start))
    first = start / norm if norm > 1e-12 else _unit(rng.normal(size=start.size))
    w = np.tile(first, (chains, 1))
    logp = log_density(w)
    kept: list[FloatArray] = []
    per_chain = n_samples // chains
    for i in range(burn_in + per_chain * thin):
        proposal = _unit(w + step * rng.normal(size=w.shape))
        logq = log_density(proposal)
        accept = np.log(rng.uniform(size=chains)) < logq - logp
        w = np.where(accept[:, None], proposal, w)
        logp = np.where(accept, logq, logp)
        if i >= burn_in and (i - burn_in + 1) % thin == 0:
            kept.append(w.copy())
    out: FloatArray = np.concatenate(kept, axis=0)
    return out


def _unit(v: FloatArray) -> FloatArray:
    out: FloatArray = v / np.maximum(np.linalg.norm(v, axis=-1, keepdims=True), 1e-12)
    return out
