"""The controller's diagnostics from a guard alone (no rclpy): values, levels, latencies."""

import numpy as np

from damper_control.core import control_params as cp, controller_status as cs
from damper_control.core import guard as gd

MS = 1_000_000


class _Guard:
    def __init__(self, **over):
        vals = dict(cp.default_values(), dampers=['fl', 'fr'], c_min=500.0, c_max=2000.0,
                    mode='passive', **{'curve.form': 'multipoint',
                                       'curve.velocities': [-1.0, 1.0],
                                       'curve.coefficients': [1000.0, 1000.0]})
        vals.update(over)
        self.sent = []
        self.g = gd.SampleGuard(cp.build_law(vals), cp.GuardConfig.from_values(vals),
                                lambda stamp, out: self.sent.append(out.copy()))
        self.k = 0

    def send(self, vel):
        self.k += 1
        self.g.ride(self.k * MS, [0.0] * len(vel), vel, self.k * MS)


def test_the_levels_follow_the_stages():
    r = _Guard()
    levels = []
    values = cs.status_values(r.g)
    out, seen = cs.statuses(r.g, values, 'active', 0)
    levels.append([e[1] for e in out])  # no sample yet: the dampers are stale
    r.send([0.1, 0.1])
    out, seen = cs.statuses(r.g, cs.status_values(r.g), 'active', seen)
    levels.append([e[1] for e in out])
    r.send([0.1, 99.0])  # fr implausible: a fault, fr served from its last values
    out, seen = cs.statuses(r.g, cs.status_values(r.g), 'active', seen)
    levels.append([e[1] for e in out])
    assert seen == 1 and 'since the last report' in out[0][2]
    out, seen = cs.statuses(r.g, cs.status_values(r.g), 'inactive', seen)
    levels.append([e[1] for e in out])
    assert levels == [['OK', 'STALE', 'STALE'], ['OK', 'OK', 'OK'],
                      ['WARN', 'OK', 'WARN'], ['STALE', 'STALE', 'STALE']]
    assert [e[0] for e in out] == ['damper control', 'damper fl', 'damper fr']
    assert out[2][3]['stage'] == 'substitute' and out[2][2] == 'substitute (not active)'


def test_a_failsafe_is_an_error_naming_its_reason():
    r = _Guard(substitute_time=0.0)
    r.send([0.1, float('nan')])
    values = cs.status_values(r.g)
    out, _ = cs.statuses(r.g, values, 'active', 0)
    assert values['failsafe'] == 'true' and values['failsafe_dampers'] == 'fr'
    assert out[0][1] == 'ERROR' and out[0][2] == f'failsafe: {values["failsafe_reason"]}'
    assert values['stage.fr'] == 'failsafe' and values['fault.nonfinite'] == '1'


def test_latency_percentiles_keep_the_latest_of_a_wrapped_ring():
    ring = np.zeros(8, dtype=np.int64)
    for i in range(12):  # 12 latencies of 1..12 us into a ring of 8: 5..12 remain
        ring[i & 7] = (i + 1) * 1000
    p = cs.latency_percentiles(ring, 12, 100)
    assert p['max'] == 12.0 and p['p50'] == 8.5  # the median of 5..12
    assert cs.latency_percentiles(ring, 12, 2) == {'p50': 11.5, 'p90': 11.9,
                                                   'p99': 11.99, 'max': 12.0}
    assert cs.latency_percentiles(ring, 0, 100) == {}
