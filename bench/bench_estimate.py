"""The controller's v_d estimate on the vehicle configurations, against the true v_d.

Prints docs/damper.md's table (``make docs-tables``): for the quarter car and the truck
(config/<model>_vehicle.yaml: 12-bit position-only ride height, 0.1 mm noise), the true
damper velocity's RMS, the RMS error of the controller's estimate from the quantized noisy
positions, and the same error with exact positions (``sensors.adc_bits=0``,
``sensors.position_noise_std=0``): what the differentiator alone costs. The scenario is
``run_scenario --plant-config config/<model>_vehicle.yaml --transport inproc`` (class D,
50 km/h, 50 s, seed 1, the curve law), whose ``--json`` reports the error as
``v_estimate_rms_error``; RMS over the run and every damper.

    python bench/bench_estimate.py
"""

import os
import sys
import time

import numpy as np

from damper_control.core.paths import config_path
from damper_control.tools.inproc import run_inproc
from sim_plant.scenario import Scenario

EXACT = (('sensors.adc_bits', 0), ('sensors.position_noise_std', 0.0))
LABELS = {'quarter_car': 'quarter car', 'truck': 'truck (cabin mounts)'}


def figures(model, overrides=()):
    """Return ``(true v_d RMS, estimate error RMS)`` (m/s) of one vehicle run."""
    run = run_inproc(Scenario(model=model, plant_config=str(config_path(f'{model}_vehicle.yaml')),
                              plant_overrides=overrides))
    v_d = run.result.v_d[0]
    err = run.measured['v_estimate'] - v_d
    return float(np.sqrt(np.mean(v_d ** 2))), float(np.sqrt(np.mean(err ** 2)))


def main():
    """Print the table; returns 0."""
    t0 = time.perf_counter()
    print('v_d estimate on the vehicle configurations (class D, 50 km/h, 50 s, seed 1)\n')
    print('| model | true v_d RMS | estimate error RMS | with exact positions |')
    print('|---|---|---|---|')
    for model, label in LABELS.items():
        true, err = figures(model)
        _, exact = figures(model, EXACT)
        print(f'| {label} | {true:.3f} m/s | {err:.3f} m/s | {exact:.3f} m/s |', flush=True)
    print(f'\n({time.perf_counter() - t0:.0f} s, load average '
          f'{"/".join(f"{x:.2f}" for x in os.getloadavg())}, {os.cpu_count()} cores)')
    return 0


if __name__ == '__main__':
    sys.exit(main())
