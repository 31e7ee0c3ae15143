"""Sensor faults (core/faults.py): the form, and what each kind does to a sample."""

import math
import re

import numpy as np
import pytest

from damper_control.core.faults import (Fault, FaultError, FaultPlan, OUT_OF_RANGE_MPS,
                                        parse_fault)


def test_the_form_reads_back_as_written():
    for text in ('dropout@10+0.1', 'nan:fl@20+0.5', 'stuck@0+1', 'range:rr@1.5+0.02',
                 'body@3+2'):
        assert parse_fault(text).text() == text
    assert parse_fault('nan:fl@20+0.5') == Fault('nan', 'fl', 20.0, 0.5)


@pytest.mark.parametrize('text, words', [
    ('drop@1+1', 'expected one of'), ('nan@1', 'KIND[:DAMPER]@START+DURATION'),
    ('nan@x+1', 'seconds'), ('nan@1+0', 'duration_s'), ('nan@-1+1', 'start_s'),
    ('dropout:fl@1+1', 'no :DAMPER'), ('nan@inf+1', 'start_s')])
def test_a_bad_fault_says_why(text, words):
    with pytest.raises(FaultError, match=re.escape(words)):
        parse_fault(text)


def test_a_fault_must_fit_the_run():
    with pytest.raises(FaultError, match='no damper'):
        FaultPlan((parse_fault('nan:xx@1+1'),), ('fl', 'fr'))
    with pytest.raises(FaultError, match='after the run'):
        FaultPlan((parse_fault('nan@60+1'),), ('fl',), duration_s=50.0)


def test_each_kind_changes_only_its_damper_and_only_while_it_acts():
    plan = FaultPlan((parse_fault('nan:fr@1+0.5'), parse_fault('stuck:fl@2+1'),
                      parse_fault('range:fr@4+0.001'), parse_fault('dropout@5+0.1'),
                      parse_fault('body@6+1')), ('fl', 'fr'))
    rows = []
    for k in range(8000):
        t = k * 1e-3
        p, v = np.array([t, -t]), np.array([2 * t, -2 * t])
        sent = plan.ride(t, p, v)
        rows.append((t, sent, p.copy(), v.copy(), plan.body_sent(t)))
    by_t = {round(t, 3): r for t, *r in rows}
    sent, p, v, _ = by_t[1.2]
    assert sent and p[0] == 1.2 and math.isnan(p[1]) and math.isnan(v[1]) and v[0] == 2.4
    sent, p, v, _ = by_t[1.5]  # the end is exclusive
    assert not np.isnan(p).any()
    # stuck from 2 s: the last values before 2 s, held to 3 s
    for t in (2.0, 2.5, 2.999):
        _, p, v, _ = by_t[t]
        assert p[0] == pytest.approx(1.999) and v[0] == pytest.approx(3.998)
        assert p[1] == pytest.approx(-t)
    assert by_t[3.0][1][0] == 3.0
    assert by_t[4.0][2][1] == OUT_OF_RANGE_MPS and by_t[4.001][2][1] == -8.002
    dropped = [t for t, s, *_ in rows if not s]
    assert len(dropped) == 100 and min(dropped) == 5.0 and max(dropped) == pytest.approx(5.099)
    lost = [t for t, *_, b in rows if not b]
    assert len(lost) == 1000 and min(lost) == 6.0


def test_a_position_only_sensor_has_no_velocity_to_corrupt():
    plan = FaultPlan((parse_fault('nan@0+1'),), ('qc',))
    p = np.array([0.01])
    assert plan.ride(0.0, p, None) and math.isnan(p[0])
