"""What the bus rate costs in comfort: the vehicle run at 500 and 200 Hz against 1 kHz.

The schedule of ``config/can/damper_fd.yaml`` sets, per rate, the sample period and the
loop's command delay (sensor frame, compute, setpoint frame: ``damper_control.can.budget``);
the quarter-car vehicle configuration (12-bit ride-height ADC, 10 ms valve lag, position
only, v_d estimated) runs the curve controller on ``--seeds`` fresh ISO 8608 roads (seeds
from 7000, never used for training) with each rate, and the comfort figure (Wk RMS of the
heave) of each rate is compared with 1 kHz's on the same road (the 1 kHz road realization
taken every 1000 / rate samples; the plant steps at the controller's rate): the mean paired
change and its 95 % t-interval. The compiled batch kernel runs it (``simulate_batch_hw``), the same
loop as the run over CAN where the DBC carries the values exactly.

    python bench/bench_can_rates.py --seeds 12 --duration 30
"""

import argparse
import os
import sys
import time

import numpy as np

from damper_control.can import budget, contract
from damper_control.core.paths import config_dir
from damper_control.tools.analysis import paired_change
from damper_control.tools.inproc import prepare_inproc
from sim_plant.hardware import vehicle_figures
from sim_plant.road import build_road
from sim_plant.scenario import Scenario

SEED0 = 7000
RATES = (1000, 500, 200)
VEHICLE = os.path.join(config_dir(), 'quarter_car_vehicle.yaml')


def roads_1k(seeds, duration, grade):
    """Return each seed's road at 1 kHz ``(N + 1, r)``: one realization for every rate."""
    out = []
    for seed in seeds:
        scn = Scenario(plant_config=VEHICLE, duration=duration, dt=0.001, seed=seed,
                       road_grade=grade)
        st = prepare_inproc(scn)
        out.append(build_road(st.scenario, st.plant))
    return out


def comfort(rate, delay, seeds, roads, duration, grade):
    """Return the Wk RMS (m/s^2) of each road at ``rate`` Hz with ``delay`` samples.

    The plant steps at the controller's rate on the 1 kHz road taken every 1000 / rate
    samples: the same road for every rate, so the comparison is paired.
    """
    out = []
    for seed, road1k in zip(seeds, roads):
        scn = Scenario(plant_config=VEHICLE, duration=duration, dt=1.0 / rate, seed=seed,
                       road_grade=grade, plant_overrides=(('damper.command_delay', delay),))
        st = prepare_inproc(scn)
        road = np.ascontiguousarray(road1k[::1000 // rate])
        c, _, _ = vehicle_figures(st.plant, st.scenario.dt, road[None], np.array([seed]),
                                  st.law, st.params[None, :], discard_s=2.0)
        out.append(float(c[0]))
    return np.array(out)


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument('--seeds', type=int, default=12)
    p.add_argument('--duration', type=float, default=30.0)
    p.add_argument('--grade', default='D')
    args = p.parse_args(argv)
    seeds = list(range(SEED0, SEED0 + args.seeds))
    fd = contract.load(os.path.join(config_dir(), 'can', 'damper_fd.yaml'), rate=100)
    print(f'load: {os.getloadavg()[0]:.2f} (1 min), {args.seeds} roads of class '
          f'{args.grade}, {args.duration:g} s each (first 2 s discarded)')
    res = {}
    roads = roads_1k(seeds, args.duration, args.grade)
    for rate in RATES:
        delay = budget.budget(fd, rate).command_delay
        t0 = time.perf_counter()
        res[rate] = comfort(rate, delay, seeds, roads, args.duration, args.grade)
        print(f'{rate:5d} Hz  command_delay {delay} samples ({1e3 * delay / rate:.1f} ms): '
              f'Wk RMS {res[rate].mean():.4f} m/s^2 (mean of {len(seeds)} roads, '
              f'{time.perf_counter() - t0:.1f} s)')
    for rate in RATES[1:]:
        mean, lo, hi, n = paired_change(res[rate], res[RATES[0]])
        print(f'{rate:5d} Hz vs {RATES[0]} Hz: comfort {mean:+.2f} % [{lo:+.2f}, {hi:+.2f}] '
              f'(95 % paired t-interval, n = {n}; + = worse)')
    return 0


if __name__ == '__main__':
    sys.exit(main())
