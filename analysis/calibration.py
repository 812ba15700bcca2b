"""A Bayesian calibration of a few continuous settings against the paper's stated numbers.

The simulator is too costly to sample a posterior directly (one parameter set is a dozen impacts), so each
target quantity (analysis/screen.py: a mean, a slope against V_in or a wet change) is emulated over the
parameter box by a Gaussian process fitted to the sets run so far, each set's value carrying its own
bootstrap variance over impact points as noise. The paper's statement is the data: the target's value
lies in [low, high] (a point where low = high), known to its stated precision p. With the emulator's
prediction N(mu, s^2) at theta and the precision as a Gaussian reading error, the likelihood of theta is

    P(low <= Y <= high),  Y ~ N(mu(theta), s(theta)^2 + p^2)     (a one-sided bound drops the other end)

and a point target's is the density of its value under the same normal. The prior is uniform on the box;
the posterior is carried by a fixed scrambled-Sobol cloud of candidates, weighted by the product of the
targets' likelihoods. Rounds follow GrainLearning's iterative Bayesian filter in spirit: the next sets
are drawn from the current posterior, so the runs gather where the posterior is, and the emulator is
refitted on every set run so far. Units are the unit box [0, 1]^k; campaign/calibrate.py maps to the
settings' own units.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy import stats
from scipy.linalg import cho_factor, cho_solve
from scipy.stats import qmc

LENGTH_SCALES = (0.15, 0.25, 0.4, 0.6, 1.0, 1.6)
"""Candidate GP length scales in unit-box coordinates; the one of largest marginal likelihood is used."""


def sobol_unit(n: int, dims: int, seed: int) -> np.ndarray:
    """n scrambled Sobol points in [0, 1]^dims (n rounded up to a power of 2 inside, the first n kept)."""
    m = int(np.ceil(np.log2(max(n, 2))))
    return qmc.Sobol(dims, scramble=True, seed=seed).random_base2(m)[:n]


@dataclass
class Emulator:
    """A Gaussian process with a squared-exponential kernel over the unit box, a constant mean, and a
    known noise variance per training point (its bootstrap variance)."""
    x: np.ndarray
    mean: float
    amplitude: float
    length: float
    alpha: np.ndarray
    chol: tuple

    def predict(self, x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Predictive mean and standard deviation (of the latent function) at the rows of x."""
        k = _kernel(np.atleast_2d(x), self.x, self.amplitude, self.length)
        mu = self.mean + k @ self.alpha
        v = cho_solve(self.chol, k.T)
        var = np.maximum(self.amplitude - np.einsum("ij,ji->i", k, v), 0.0)
        return mu, np.sqrt(var)


def _kernel(a: np.ndarray, b: np.ndarray, amplitude: float, length: float) -> np.ndarray:
    d2 = np.sum((a[:, None, :] - b[None, :, :]) ** 2, axis=-1)
    return amplitude * np.exp(-0.5 * d2 / length**2)


def fit_emulator(x: np.ndarray, y: np.ndarray, noise_var: np.ndarray) -> Emulator:
    """The GP through the finite (x, y) rows; the amplitude is y's variance (at least the noise's, and
    never zero), the length scale the LENGTH_SCALES entry of largest log marginal likelihood."""
    ok = np.isfinite(y) & np.isfinite(noise_var)
    x, y, noise = np.atleast_2d(x)[ok], np.asarray(y, float)[ok], np.asarray(noise_var, float)[ok]
    if len(y) < 2:
        raise ValueError(f"an emulator needs at least 2 parameter sets with a value, got {len(y)}")
    mean = float(np.mean(y))
    amplitude = max(float(np.var(y)), float(np.mean(noise)), 1e-12 * max(mean**2, 1.0))
    best = None
    for length in LENGTH_SCALES:
        cov = _kernel(x, x, amplitude, length) + np.diag(noise + 1e-9 * amplitude)
        chol = cho_factor(cov, lower=True)
        alpha = cho_solve(chol, y - mean)
        loglik = -0.5 * (y - mean) @ alpha - np.sum(np.log(np.diag(chol[0])))
        if best is None or loglik > best[0]:
            best = (loglik, Emulator(x, mean, amplitude, length, alpha, chol))
    return best[1]


def log_likelihood(mu: np.ndarray, sd: np.ndarray, low: float | None, high: float | None,
                   precision: float) -> np.ndarray:
    """ln P(the paper's statement | theta) for predictions N(mu, sd^2), read to `precision` (module docstring)."""
    scale = np.sqrt(np.square(sd) + precision**2)
    if low is not None and high is not None and low == high:
        return stats.norm.logpdf(low, mu, scale)
    upper = stats.norm.cdf((high - mu) / scale) if high is not None else 1.0
    lower = stats.norm.cdf((low - mu) / scale) if low is not None else 0.0
    return np.log(np.clip(upper - lower, 1e-300, None))


@dataclass
class Posterior:
    """Weights on the candidate cloud (unit coordinates), summing to 1."""
    candidates: np.ndarray
    weights: np.ndarray

    @property
    def effective_size(self) -> float:
        """Kish's effective sample size of the weights: how many candidates carry the posterior."""
        return float(1.0 / np.sum(np.square(self.weights)))

    def mean(self) -> np.ndarray:
        return self.weights @ self.candidates

    def sd(self) -> np.ndarray:
        return np.sqrt(self.weights @ np.square(self.candidates - self.mean()))

    def quantile(self, q: float) -> np.ndarray:
        """The weighted q-quantile of each coordinate."""
        out = []
        for j in range(self.candidates.shape[1]):
            order = np.argsort(self.candidates[:, j])
            cum = np.cumsum(self.weights[order])
            out.append(self.candidates[order[min(int(np.searchsorted(cum, q)), len(cum) - 1)], j])
        return np.array(out)

    def map_point(self) -> np.ndarray:
        """The candidate of largest weight."""
        return self.candidates[int(np.argmax(self.weights))]

    def draw(self, n: int, seed: int) -> np.ndarray:
        """n distinct candidates drawn by weight (fewer when fewer carry weight)."""
        carrying = int(np.count_nonzero(self.weights > 0))
        idx = np.random.default_rng(seed).choice(len(self.weights), size=min(n, carrying), replace=False,
                                                 p=self.weights)
        return self.candidates[idx]


@dataclass(frozen=True)
class Statement:
    """A target as the likelihood reads it: an emulated quantity's allowed interval and precision."""
    low: float | None
    high: float | None
    precision: float


def posterior(x: np.ndarray, values: dict[str, np.ndarray], noise_var: dict[str, np.ndarray],
              statements: dict[str, Statement], candidates: np.ndarray) -> tuple[Posterior, dict[str, Emulator]]:
    """The posterior over `candidates` from the sets run (rows of x, unit coordinates) and each target's
    values and bootstrap variances on them; the emulators are returned with it."""
    logw = np.zeros(len(candidates))
    emulators = {}
    for name, statement in statements.items():
        em = emulators[name] = fit_emulator(x, values[name], noise_var[name])
        mu, sd = em.predict(candidates)
        logw += log_likelihood(mu, sd, statement.low, statement.high, statement.precision)
    w = np.exp(logw - np.max(logw))
    return Posterior(candidates, w / w.sum()), emulators
