"""Batch kernel against a scipy solve_ivp RK45 baseline on the same inputs.

A 50 s quarter-car run at 1 kHz, a batch of 10 passive dampers (c from c_min to c_max) on
one class D road at 50 km/h. Both integrate the same ODE with the road linear between
samples; the baseline's tolerances are tight (rtol 1e-9) so it serves as the reference.
Prints wall times side by side and the relative RMS difference of the sprung acceleration.

    python bench/bench_simulate.py [--duration 50] [--particles 10] [--baseline-particles 10]
"""

import argparse
import time

import numpy as np
from scipy.integrate import solve_ivp

from damper_control.core import laws
from sim_plant import road
from sim_plant.models import load_plant
from sim_plant.simulate import simulate_batch


def baseline(plant, dt, z, c):
    """solve_ivp RK45 of x' = (A + B_f c C_vd) x + B_r r(t): ``-> sprung accel (N,)``."""
    a_cl = plant.closed_loop_A(c)
    b = plant.B_road[:, 0]
    n = z.shape[0] - 1
    t_grid = np.arange(n + 1) * dt

    def rhs(t, x):
        return a_cl @ x + b * np.interp(t, t_grid, z)
    sol = solve_ivp(rhs, (0.0, n * dt), plant.static_state([z[0]]), method='RK45',
                    t_eval=t_grid[:-1], rtol=1e-9, atol=1e-12, max_step=dt)
    xd = a_cl @ sol.y + b[:, None] * z[None, :-1]
    return xd[1]


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument('--duration', type=float, default=50.0)
    ap.add_argument('--particles', type=int, default=10)
    ap.add_argument('--baseline-particles', type=int, default=10,
                    help='how many of the batch the (slow) baseline integrates')
    args = ap.parse_args()
    plant, dt = load_plant('quarter_car')
    z = road.white_noise_road('D', 50 / 3.6, args.duration, dt, np.random.default_rng(1))
    cs = np.linspace(plant.c_min, plant.c_max, args.particles)
    params = cs[:, None]
    simulate_batch(plant, dt, z[:100], laws.PASSIVE, params)  # JIT warm-up
    reps = 5
    t0 = time.perf_counter()
    for _ in range(reps):
        res = simulate_batch(plant, dt, z, laws.PASSIVE, params)
    t_kernel = (time.perf_counter() - t0) / reps
    ours = res.sprung_accel
    k = min(args.baseline_particles, args.particles)
    t0 = time.perf_counter()
    ref = np.array([baseline(plant, dt, z, c) for c in cs[:k]])
    t_base = (time.perf_counter() - t0) * args.particles / k
    diff = np.sqrt(np.mean((ours[:k] - ref) ** 2, axis=1)) / np.sqrt(np.mean(ref ** 2, axis=1))
    print(f'quarter car, {args.duration:g} s at 1 kHz, batch of {args.particles} passive '
          f'dampers, class D, 50 km/h')
    print(f'{"":<28}{"wall (s)":>10}{"speed-up":>10}')
    print(f'{"solve_ivp RK45 (baseline)":<28}{t_base:>10.3f}{1.0:>10.1f}'
          + (f'   (measured on {k}, scaled)' if k < args.particles else ''))
    print(f'{"simulate_batch (ours)":<28}{t_kernel:>10.3f}{t_base / t_kernel:>10.1f}')
    print(f'relative RMS difference of sprung acceleration: max {diff.max():.2e} '
          f'(per damper: {", ".join(f"{d:.1e}" for d in diff)})')
    print(f'paper budget 500 x 10 x 50 s at this speed: {500 * t_kernel * 50 / args.duration:.0f}'
          f' s of simulation')


if __name__ == '__main__':
    main()
