"""The valve from current steps during constant-velocity strokes.

Each step of the commanded current at constant velocity is fitted apart:

- command to force (what the plant uses): the command waits ``delay``, the effective
  current follows through a first-order lag ``time_constant``
  (``i(t) = i0 + (i1 - i0) (1 - exp(-(t - t_s - delay) / tau))`` after the delay), the
  force is the identified map at the step's velocity and that current, passed through the
  hysteresis lag of the loops (a known first-order lag, so that it is not counted as valve
  lag); the force's offset and scale are fitted linearly inside (map and temperature
  errors do not bias the dynamics);
- with a measured current: command to coil current as a delay and a second order (natural
  frequency, damping, the overshoot it gives), and apart from it the hydraulic part, the
  measured current to the force as a delay and a first-order lag.

The command's sample k holds from t_k on (zero-order hold). Steps up and down and at each
velocity are reported apart; the plant's values are the medians.
"""

from dataclasses import dataclass, field
import math

import numpy as np
from scipy import optimize, signal

from damper_control.core import damper_map as dmap


@dataclass(frozen=True)
class StepFit:
    """One fitted step.

    time (s), direction (+1 up, -1 down), velocity (m/s), the fitted delay (s), time
    constant (s), RMS residual (% of the force step) and, with a measured current, the
    coil's delay (s), natural frequency (Hz), damping ratio and overshoot (%), and the
    hydraulic part apart: measured current to force, its delay (s) and time constant (s).
    """

    time: float
    direction: int
    velocity: float
    delay: float
    time_constant: float
    residual: float
    coil_delay: float = math.nan
    coil_frequency: float = math.nan
    coil_damping: float = math.nan
    coil_overshoot: float = math.nan
    hydraulic_delay: float = math.nan
    hydraulic_time_constant: float = math.nan
    window: tuple = field(default=(), repr=False, compare=False)  # (t - t_s, force, model)


def fopdt(t, t_s, i0, i1, delay, tau):
    """First order plus dead time from i0 to i1 at t_s: ``t (n,) -> (n,)`` A."""
    s = np.maximum(t - t_s - delay, 0.0)
    return i0 + (i1 - i0) * (1.0 - np.exp(-s / max(tau, 1e-6)))


def second_order_step(t, t_s, i0, i1, delay, freq, zeta):
    """Delayed underdamped second-order step from i0 to i1: ``t (n,) -> (n,)`` A."""
    s = np.maximum(t - t_s - delay, 0.0)
    wn = 2 * math.pi * freq
    z = min(zeta, 0.999)
    wd = wn * math.sqrt(1 - z * z)
    y = 1 - np.exp(-z * wn * s) * (np.cos(wd * s) + z / math.sqrt(1 - z * z) * np.sin(wd * s))
    return i0 + (i1 - i0) * y


def lag(y, tau, fs):
    """Exact first-order lag of samples ``y (n,)`` from rest at y[0]: ``-> (n,)``."""
    if tau <= 0:
        return y
    a = dmap.lag_factor(tau, 1.0 / fs)
    return signal.lfilter([a], [1.0, a - 1.0], y, zi=[(1 - a) * y[0]])[0]


def _linear_fit(model, y):
    """Residual of y against ``a model + b`` (a, b least squares): ``-> (n,)``."""
    A = np.column_stack([model, np.ones_like(model)])
    coef, *_ = np.linalg.lstsq(A, y, rcond=None)
    return A @ coef - y


def find_steps(cmd, min_step):
    """Return the indices k where the command changes by at least min_step (cmd[k] != cmd[k-1])."""
    return np.flatnonzero(np.abs(np.diff(cmd)) >= min_step) + 1


def fit_steps(t, v, force, cmd, force_of, hysteresis_lag, measured=None, before=0.03,
              after=0.15):
    """Fit every step: ``(n,) channels -> [StepFit]``.

    ``force(..)`` with gas and friction removed; ``force_of(v, i (n,)) -> (n,)`` the
    identified static force at constant velocity v; ``hysteresis_lag`` (s) the loops'
    lag. A step is used when the velocity is constant (within 10 %) over
    ``[t_s - before, t_s + after]`` and no other step falls inside.
    """
    fs = 1.0 / float(np.median(np.diff(t)))
    span = np.ptp(cmd)
    steps = find_steps(cmd, 0.2 * span) if span > 0 else np.array([], dtype=np.int64)
    out = []
    for n, k in enumerate(steps):
        a = k - int(round(before * fs))
        b = k + int(round(after * fs))
        if a < 0 or b > t.size or (n + 1 < steps.size and steps[n + 1] < b) \
                or (n > 0 and steps[n - 1] > a):
            continue
        vw = v[a:b]
        vm = float(np.median(vw))
        if vm == 0 or np.max(np.abs(vw - vm)) > 0.1 * abs(vm):
            continue
        tt, ff = t[a:b], force[a:b]
        i0, i1 = float(cmd[k - 1]), float(cmd[k])
        t_s = float(t[k])

        def resid(p):
            i = fopdt(tt, t_s, i0, i1, p[0], p[1])
            return _linear_fit(lag(force_of(vm, i), hysteresis_lag, fs), ff)
        # A few starts: the delay's cost has kinks.
        best = min((optimize.least_squares(resid, x0=[d0, 0.01], bounds=([0, 1e-4], [0.05, 0.2]),
                                           x_scale=[1e-3, 1e-2])
                    for d0 in (0.0005, 0.002, 0.005)), key=lambda sol: sol.cost)
        model = best.fun + ff
        df = abs(force_of(vm, np.array([i1]))[0] - force_of(vm, np.array([i0]))[0])
        res = 100 * float(np.sqrt(np.mean(best.fun ** 2))) / max(df, 1e-9)
        extra = {}
        if measured is not None:
            mw = measured[a:b]

            # Named, not lambdas: mypy cannot infer a lambda for scipy-stubs' Concatenate.
            def coil_resid(p: np.ndarray) -> np.ndarray:
                return second_order_step(tt, t_s, i0, i1, p[0], p[1], p[2]) - mw
            sol = optimize.least_squares(
                coil_resid,
                x0=[0.001, 0.5 * fs / 10, 0.7], bounds=([0, 1.0, 0.05], [0.05, fs / 2, 0.999]))
            z = sol.x[2]
            extra = dict(coil_delay=float(sol.x[0]), coil_frequency=float(sol.x[1]),
                         coil_damping=float(z),
                         coil_overshoot=100 * math.exp(-math.pi * z / math.sqrt(1 - z * z))
                         if z < 0.999 else 0.0)
            # The hydraulic part apart: measured coil current -> force (a delay and a lag).

            def hyd_resid(p: np.ndarray) -> np.ndarray:
                return _linear_fit(lag(force_of(vm, lag(np.interp(tt - p[0], tt, mw), p[1], fs)),
                                       hysteresis_lag, fs), ff)
            hyd = optimize.least_squares(
                hyd_resid,
                x0=[0.0005, 0.01], bounds=([0, 1e-4], [0.05, 0.2]), x_scale=[1e-3, 1e-2])
            extra.update(hydraulic_delay=float(hyd.x[0]), hydraulic_time_constant=float(hyd.x[1]))
        out.append(StepFit(t_s, 1 if i1 > i0 else -1, vm, float(best.x[0]), float(best.x[1]),
                           res, **extra, window=(tt - t_s, ff, model)))
    return out


def fit_hysteresis_lag(fs, force, static):
    """Return the hysteresis lag (s) of loops: the lag of the static force that fits.

    ``force (n,)``: gas and friction removed; ``static (n,)``: the identified map along the
    same motion. Bounded in [0, 50 ms].
    """
    res = optimize.minimize_scalar(
        lambda tau: float(np.mean((lag(static, tau, fs) - force) ** 2)), bounds=(0.0, 0.05),
        method='bounded', options={'xatol': 1e-6})
    return float(res.x)
