"""Draw docs/figures/can_currents.png: commanded and measured valve currents over CAN FD.

A 3 s run of the quarter-car vehicle configuration over the shipped CAN FD schedule
(config/can/damper_fd.yaml, 500 Hz, python-can's virtual bus): the controller's valve
current command as the setpoint frame carried it, the current the ECU applied (one cycle
later), the measured coil current of the ECU's status frame (a second-order current loop:
lag and overshoot) and the valve's effective current in the plant (the 10 ms hydraulic lag).
A short window is drawn so that the sample steps show; the run starts with a forced loss
of setpoint frames (from 1.0 s, 30 ms) to show the ECU's hold and ramp to fallback.

Run from the repository root: ``python docs/make_can_figure.py`` (needs matplotlib).
"""

import os

import matplotlib
matplotlib.use('Agg')  # noqa: I202
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from damper_control.core.paths import config_dir  # noqa: E402
from damper_control.tools.canrun import run_can  # noqa: E402
from sim_plant.scenario import Scenario  # noqa: E402

OUT = os.path.join(os.path.dirname(os.path.abspath(__file__)), 'figures', 'can_currents.png')


def main():
    """Run and draw."""
    scn = Scenario(plant_config=os.path.join(config_dir(), 'quarter_car_vehicle.yaml'),
                   duration=3.0, dt=0.002, plant_overrides=(('damper.command_delay', 1),))
    r = run_can(scn, os.path.join(config_dir(), 'can', 'damper_fd.yaml'),
                lost_setpoints=(1.0, 0.03))
    t = np.arange(r.run.n_steps) * scn.dt
    w = (t >= 0.9) & (t <= 1.2)
    fig, ax = plt.subplots(figsize=(8, 3.6), dpi=120)
    ax.step(t[w], r.run.currents[w, 0], where='post', lw=1.0, label='command (setpoint frame)')
    ax.step(t[w], r.applied_by_ecu[w, 0], where='post', lw=1.0,
            label='applied by the ECU (next cycle; hold, ramp to fallback)')
    ax.plot(t[w], r.measured_current[w, 0], lw=1.0, label='measured coil current')
    ax.plot(t[w], r.run.result.applied[0, w, 0], lw=1.0, label='effective valve current')
    ax.axvspan(1.0, 1.03, color='0.9', label='setpoint frames lost')
    ax.set_xlabel('time (s)')
    ax.set_ylabel('current (A)')
    ax.set_title('CAN FD 500 kbit/s / 2 Mbit/s at 500 Hz: quarter car, class D, 50 km/h')
    ax.legend(fontsize=7, loc='upper right')
    fig.tight_layout()
    fig.savefig(OUT)
    print(OUT)


if __name__ == '__main__':
    main()
