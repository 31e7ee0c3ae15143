"""The bridge's per-sample cost: frames to a sample and a command to frames, in microseconds.

Per sample of the shipped CAN FD map (``config/can/damper_fd.yaml``, 4 corners): the ECU's
sensor frame decoded, E2E-checked and turned into a sample (``ControllerLink.on_frame``),
the ECU status frame likewise, and the command encoded and protected into the setpoint
frame (``ControllerLink.setpoints``); beside the sample period (2 ms at 500 Hz) the path
must fit in. The E2E CRC alone (autosar-e2e, C) and cantools' decode are timed apart to
show where the time goes.

    python bench/bench_can_link.py --samples 20000
"""

import argparse
import os
import sys
import time

import numpy as np

from damper_control.can import contract
from damper_control.can.bridge import ControllerLink
from damper_control.can.ecu import EcuLink
from damper_control.core.paths import config_dir


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument('--samples', type=int, default=20000)
    args = p.parse_args(argv)
    c = contract.load(os.path.join(config_dir(), 'can', 'damper_fd.yaml'))
    corners = list(c.corners)
    ctl, ecu = ControllerLink(c, corners), EcuLink(c, corners)
    n = args.samples
    rng = np.random.default_rng(1)
    pos = -0.1 + rng.integers(0, 4096, (n, 4)) * (0.2 / 4096)
    frames = [ecu.sensor_frames(k * 2_000_000, pos[k]) + ecu.status_frames(
        np.full(4, 1.0), 0, 0) for k in range(n)]
    coef, cur = np.full(4, 1000.0), np.full(4, 1.0)
    print(f'load: {os.getloadavg()[0]:.2f} (1 min), {n} samples, 4 corners, CAN FD')
    t0 = time.perf_counter()
    for k in range(n):
        for fid, data, _ in frames[k]:
            ctl.on_frame(fid, data, k * 2_000_000)
    t1 = time.perf_counter()
    for k in range(n):
        ctl.setpoints(k * 2_000_000, coef, cur, mode=1)
    t2 = time.perf_counter()
    prof = c.messages['Sensors'].profile
    payload = frames[0][0][1]
    for _ in range(n):
        prof.crc_ok(payload)
    t3 = time.perf_counter()
    msg = c.db.get_message_by_name('Sensors')
    for _ in range(n):
        msg.decode(payload, decode_choices=False, scaling=False)
    t4 = time.perf_counter()
    rx, tx = 1e6 * (t1 - t0) / n, 1e6 * (t2 - t1) / n
    print(f'frames -> sample (sensor + status frame): {rx:.1f} us per sample')
    print(f'command -> setpoint frame:                 {tx:.1f} us per sample')
    print(f'  of which: E2E P05 check {1e6 * (t3 - t2) / n:.1f} us, cantools decode of the '
          f'sensor frame {1e6 * (t4 - t3) / n:.1f} us')
    print(f'total {rx + tx:.1f} us = {100 * (rx + tx) / 2000:.1f} % of the 2 ms sample period')
    return 0


if __name__ == '__main__':
    sys.exit(main())
