"""The online road estimate and the scheduler: model response, accuracy, hysteresis, bounds."""

import math

from hypothesis import given, settings, strategies as st
import numpy as np
import pytest
from scipy.linalg import solve_continuous_lyapunov

from damper_control.core import curves, laws
from damper_control.core import road_estimate as re
from damper_control.core.curve_set import CurveSet
from sim_plant.models import load_plant
from sim_plant.road import build_road
from sim_plant.scenario import Scenario
from sim_plant.simulate import simulate_batch

V = curves.STANDARD_VELOCITIES


def params(**kw):
    base = dict(block_s=0.25, window_s=4.0, hysteresis=0.15, dwell_s=2.0, blend_s=1.0,
                rise_window_s=0.0, rise_margin=0.35, speed_timeout_s=0.5, min_speed_kmh=5.0)
    base.update(kw)
    return re.ScheduleParams(**base)


def lyapunov_variance(plant, c, u, gq):
    """Deflection and v_d variance from the Lyapunov equation of the road-augmented plant."""
    A = plant.closed_loop_A([c])
    n = A.shape[0]
    a = 2 * math.pi * plant.road.n00 * u
    b = 2 * math.pi * plant.road.n0 * math.sqrt(gq * u)
    aa = np.zeros((n + 1, n + 1))
    aa[:n, :n] = A
    aa[:n, n:] = plant.B_road
    aa[n, n] = -a
    bb = np.zeros((n + 1, 1))
    bb[n, 0] = b
    # W has a one-sided PSD of 1: two-sided intensity 1/2.
    P = solve_continuous_lyapunov(aa, -0.5 * bb @ bb.T)
    out = []
    for C in (plant.C_defl, plant.C_vd):
        cc = np.hstack((C, [[0.0]]))
        out.append((cc @ P @ cc.T)[0, 0])
    return out


@pytest.mark.parametrize('c', [500.0, 1200.0, 2000.0])
@pytest.mark.parametrize('kmh', [30.0, 90.0])
def test_response_integral_equals_lyapunov(c, kmh):
    plant, _ = load_plant('quarter_car')
    u = kmh / 3.6
    f = re.frequency_grid()
    C = np.vstack((plant.C_defl, plant.C_vd))
    k = re.variance_per_gq(re.frequency_response(plant.closed_loop_A([c]), plant.B_road, C, f),
                           f, plant.road_delays, plant.road_tracks, u, plant.road.n0,
                           plant.road.n00)
    want = np.array(lyapunov_variance(plant, c, u, 1.0))
    np.testing.assert_allclose(k, want, rtol=1e-5)
    # The table interpolates between grid points within 1 %.
    table = re.response_table(plant)
    kd, kv = np.empty(1), np.empty(1)
    table.lookup(c, u, kd, kv)
    np.testing.assert_allclose([kd[0], kv[0]], want, rtol=1e-2)


def test_wheel_paths_and_delays_combine_as_correlated_inputs():
    # Two identical quarter cars side by side; y = sum of their deflections.
    qc, _ = load_plant('quarter_car')
    A = np.kron(np.eye(2), qc.closed_loop_A([800.0]))
    B = np.kron(np.eye(2), qc.B_road)
    C = np.hstack((qc.C_defl, qc.C_defl))
    f = re.frequency_grid()
    H = re.frequency_response(A, B, C, f)
    single = lyapunov_variance(qc, 800.0, 10.0, 1.0)[0]
    args = (10.0, qc.road.n0, qc.road.n00)
    # Independent wheel paths: variances add. One path, no delay: amplitudes add.
    assert re.variance_per_gq(H, f, (0.0, 0.0), (0, 1), *args)[0] == pytest.approx(
        2 * single, rel=1e-5)
    assert re.variance_per_gq(H, f, (0.0, 0.0), (0, 0), *args)[0] == pytest.approx(
        4 * single, rel=1e-5)
    # The difference of two cars on one path without delay vanishes; with a delay, sum and
    # difference share the total 4 var (|a + b|^2 + |a - b|^2 = 2 |a|^2 + 2 |b|^2).
    D = np.hstack((qc.C_defl, -qc.C_defl))
    HD = re.frequency_response(A, B, D, f)
    assert re.variance_per_gq(HD, f, (0.0, 0.0), (0, 0), *args)[0] < 1e-12 * single
    both = (re.variance_per_gq(H, f, (0.0, 3.0), (0, 0), *args)[0]
            + re.variance_per_gq(HD, f, (0.0, 3.0), (0, 0), *args)[0])
    assert both == pytest.approx(4 * single, rel=1e-5)
    assert re.variance_per_gq(HD, f, (0.0, 3.0), (0, 0), *args)[0] > 0.1 * single


def test_class_coordinate_and_letters_follow_iso_8608():
    assert re.class_coordinate(1024e-6) == pytest.approx(3.0)
    assert re.class_letter(1024e-6) == 'D' and re.class_letter(64e-6) == 'B'
    # Class limits are x2 and /2 of the geometric mean.
    assert re.class_letter(1024e-6 * 1.99) == 'D' and re.class_letter(1024e-6 * 2.01) == 'E'
    assert re.class_letter(16e-6 / 2.01) == '' and re.class_letter(math.nan) == ''


def _passive_run(plant, dt, c, grade, kmh, seed, duration=120.0):
    scn = Scenario(road_grade=grade, speed_kmh=kmh, duration=duration, seed=seed, dt=dt)
    z = build_road(scn, plant)
    res = simulate_batch(plant, dt, z, laws.PASSIVE, np.array([[c]]))
    return res


@pytest.mark.parametrize('c', [500.0, 2000.0])
def test_estimate_allows_for_the_damping(c):
    """A passive damper at either end gives Gq within 15 % on fresh roads (class D, 50 km/h).

    The response per unit Gq differs by a factor 4 between c_min and c_max (a whole class),
    so an estimate that ignored the damping would be a class off at one end.
    """
    plant, dt = load_plant('quarter_car')
    table = re.response_table(plant)
    gqs = []
    for seed in (7001, 7002):
        res = _passive_run(plant, dt, c, 'D', 50.0, seed)
        n = res.t.size
        est = re.estimate_series(table, dt, params(), res.deflection[0], res.v_d[0],
                                 res.command[0], np.full(n, 50.0 / 3.6))
        per = 16
        gqs.extend(est[2 * per::per])  # non-overlapping windows after the start-up
    assert np.mean(gqs) == pytest.approx(1024e-6, rel=0.15)
    assert np.mean([re.class_letter(g) == 'D' for g in gqs]) >= 0.9, gqs
    kd_lo, kd_hi = np.empty(1), np.empty(1)
    table.lookup(500.0, 50 / 3.6, kd_lo, np.empty(1))
    table.lookup(2000.0, 50 / 3.6, kd_hi, np.empty(1))
    assert kd_lo[0] / kd_hi[0] > 3.0


@pytest.mark.parametrize('clip', [0.0, 2.0])
def test_per_sample_estimator_equals_series(clip):
    plant, dt = load_plant('quarter_car')
    table = re.response_table(plant, block_s=0.25)
    res = _passive_run(plant, dt, 900.0, 'C', 70.0, 7003, duration=10.0)
    d, v, c = res.deflection[0], res.v_d[0], res.command[0]
    sp = np.full(d.shape[0], 70.0 / 3.6)
    sp[4000:4100] = math.nan  # a gap in the speed invalidates the window around it
    series = re.estimate_series(table, dt, params(block_clip=clip), d, v, c, sp)
    est = re.RoadEstimator(table, 1, dt, params(block_clip=clip))
    got = [est.gq for k in range(d.shape[0]) if est.update(d[k], v[k], c[k], sp[k])]
    np.testing.assert_allclose(got, series, rtol=1e-12)
    assert np.isnan(series[16 + 15]) and np.isfinite(series[-1])


@pytest.mark.parametrize('c, kmh, grade', [(900.0, 70.0, 'C'), (1800.0, 30.0, 'D')])
def test_block_scatter_of_the_model_matches_the_simulated_blocks(c, kmh, grade):
    """The table's cv2 against the block estimates of simulated roads (passive damper).

    4 roads x 300 s = 4800 blocks of 0.25 s, each the estimator's block estimate (mean over
    both channels of ``mean(y^2) / K``); their squared coefficient of variation is the
    model's within 10 % (the seeds' own values spread by about +-7 %).
    """
    plant, dt = load_plant('quarter_car')
    table = re.response_table(plant, block_s=0.25)
    u = kmh / 3.6
    kd, kv = np.empty(1), np.empty(1)
    table.lookup(c, u, kd, kv)
    blocks = []
    for seed in (7011, 7012, 7013, 7014):
        res = _passive_run(plant, dt, c, grade, kmh, seed, duration=300.0)
        n = (res.t.size // 250) * 250
        d2 = np.mean(res.deflection[0, :n, 0].reshape(-1, 250) ** 2, axis=1)
        v2 = np.mean(res.v_d[0, :n, 0].reshape(-1, 250) ** 2, axis=1)
        blocks.append(0.5 * (d2 / kd[0] + v2 / kv[0])[4:])  # past the start-up
    g = np.concatenate(blocks)
    assert np.var(g) / np.mean(g) ** 2 == pytest.approx(table.lookup_cv2(c, u), rel=0.10)


def test_the_incomplete_gamma_and_the_median_are_scipys():
    # the node's own P(a, x) and gamma median (no scipy in the node) against scipy.special,
    # on both branches (series below a + 1, continued fraction above) and at the ends
    from scipy import special
    for a in (0.5, 0.8, 1.0, 1.5, 2.0, 3.3, 5.0, 12.0, 40.0):
        for x in (0.0, 1e-8, 0.01, 0.4, 1.0, a, a + 1.0, 2.5 * a + 3, 8 * a + 30):
            assert re.gammainc(a, x) == pytest.approx(special.gammainc(a, x), abs=1e-13)
        assert re.gamma_median(a) == pytest.approx(special.gammaincinv(a, 0.5), rel=1e-12)


@pytest.mark.parametrize('cv2', [0.3, 0.6])
def test_the_clipped_mean_ratio_is_that_of_gamma_samples(cv2):
    x = np.random.default_rng(5).gamma(1.0 / cv2, cv2, size=400_000)
    want = np.mean(np.minimum(x, 2.0 * np.median(x))) / np.mean(x)
    assert re.clipped_mean_ratio(cv2, 2.0) == pytest.approx(want, rel=2e-3)


def test_the_robust_window_is_unbiased_and_a_short_burst_moves_it_less():
    """block_clip: gamma blocks of the table's cv2 keep their mean; a burst counts less.

    I.i.d. gamma blocks (cv2 0.5, mean g): the clipped window's mean over 4000 windows is g
    within 2 % (the plain window's is g by construction). A burst of 4 blocks at 3 x a
    window of constant blocks (the truck's pothole: about 1 s, 0.8 class up) moves the
    plain window by log4(24 / 16) = 0.29 class, the clipped one by log4(20 / 16) = 0.16
    (the four enter at twice the median).
    """
    c, u = np.array([300.0, 3000.0]), np.array([2.0, 40.0])
    table = re.ResponseTable(c, u, np.ones((2, 2, 1)), np.ones((2, 2, 1)), block_s=0.25,
                             cv2=np.full((2, 2), 0.5))
    est = re.RoadEstimator(table, 1, 1e-3, params(block_clip=2.0))
    est.block_ratio(1000.0, 1.0, 10.0)
    g = 64e-6
    x = np.random.default_rng(6).gamma(2.0, 0.5 * g, size=4000 * 16)
    got = []
    for i, b in enumerate(x):
        est.push_block(b)
        if i % 16 == 15:
            got.append(est.gq)
    assert np.mean(got) == pytest.approx(g, rel=0.02)
    moves = []
    for p in (params(), params(block_clip=2.0)):
        est = re.RoadEstimator(table, 1, 1e-3, p)
        est.block_ratio(1000.0, 1.0, 10.0)
        for _ in range(16):
            est.push_block(g)
        before = est.gq
        for _ in range(4):
            est.push_block(3 * g)
        moves.append(math.log(est.gq / before) / math.log(4.0))
    np.testing.assert_allclose(moves, [math.log(1.5, 4), math.log(1.25, 4)], rtol=1e-12)


def test_a_lasting_rise_enters_the_robust_window_whole():
    """The newest half window 2^event_classes x the median or more: the plain mean.

    Window of constant g, event_classes 1.5 (2.83 x; a block 8 x opens an event). Four
    blocks at 3 g (a pothole's second on the truck): the newest 8 blocks sum to 16 g, under
    8 x 2.83 g: clipped at 2 g, (12 + 8) g / 16 over the ratio. Four at 6 g (1.3 class up,
    below an event): 28 g, a lasting rise: (12 + 24) g / 16 exactly.
    """
    c, u = np.array([300.0, 3000.0]), np.array([2.0, 40.0])
    table = re.ResponseTable(c, u, np.ones((2, 2, 1)), np.ones((2, 2, 1)), block_s=0.25,
                             cv2=np.full((2, 2), 0.5))
    g = 64e-6
    for level, want in ((3.0, 20.0 / 16 / re.clipped_mean_ratio(0.5, 2.0)), (6.0, 36.0 / 16)):
        est = re.RoadEstimator(table, 1, 1e-3, params(block_clip=2.0, event_classes=1.5))
        est.block_ratio(1000.0, 1.0, 10.0)
        for x in [g] * 16 + [level * g] * 4:
            est.push_block(x)
        assert est.events == 0 and est.gq == pytest.approx(want * g, rel=1e-12)


def test_the_long_window_halves_a_burst_and_follows_a_drop_within_its_band():
    """long_window_s 8: the 8 s clipped mean, held within long_band (0.35) class of the 4 s.

    Constant g: four blocks at 3 g (a burst, below an event and a lasting rise) move the
    4 s window by log4(20 / 16) = 0.16 class and the 8 s one by log4(36 / 32) = 0.085:
    within the band, the estimate is the long one. A drop to g / 16 for 4 s: the 4 s window
    is g / 16, the 8 s mean (16 g + g) / 32, above the band: the estimate is g / 16 x 4^0.15
    (long_band_down).
    Both over the clipped mean's ratio (constant blocks are divided by it too).
    """
    c, u = np.array([300.0, 3000.0]), np.array([2.0, 40.0])
    table = re.ResponseTable(c, u, np.ones((2, 2, 1)), np.ones((2, 2, 1)), block_s=0.25,
                             cv2=np.full((2, 2), 0.5))
    r = re.clipped_mean_ratio(0.5, 2.0)
    g = 64e-6
    p = params(block_clip=2.0, event_classes=1.5, long_window_s=8.0)
    for blocks, want in (([g] * 32 + [3 * g] * 4, 36.0 / 32 * g / r),
                         ([g] * 32 + [g / 16] * 16, g / 16 * 4.0 ** 0.15 / r)):
        est = re.RoadEstimator(table, 1, 1e-3, p)
        est.block_ratio(1000.0, 1.0, 10.0)
        for x in blocks:
            est.push_block(x)
        assert est.events == 0 and est.gq == pytest.approx(want, rel=1e-12)
    # Until the long window is full the 4 s window's estimate stands (the warm-up as before).
    est = re.RoadEstimator(table, 1, 1e-3, p)
    est.block_ratio(1000.0, 1.0, 10.0)
    for x in [g] * 16 + [3 * g] * 4:
        est.push_block(x)
    assert math.isnan(est.gq_long) and est.gq == pytest.approx(20.0 / 16 * g / r, rel=1e-12)


def test_a_lasting_rise_enters_the_long_window_estimate_whole():
    """The 4 s window's lasting rise (its plain mean) is the estimate, not the long one."""
    c, u = np.array([300.0, 3000.0]), np.array([2.0, 40.0])
    table = re.ResponseTable(c, u, np.ones((2, 2, 1)), np.ones((2, 2, 1)), block_s=0.25,
                             cv2=np.full((2, 2), 0.5))
    g = 64e-6
    est = re.RoadEstimator(table, 1, 1e-3, params(block_clip=2.0, event_classes=1.5,
                                                  long_window_s=8.0))
    est.block_ratio(1000.0, 1.0, 10.0)
    for x in [g] * 32 + [6 * g] * 4:
        est.push_block(x)
    assert est.gq == pytest.approx(36.0 / 16 * g, rel=1e-12)


def test_a_dropped_event_stands_in_at_the_lower_of_before_and_the_hold_end():
    """event_lower_end 1: the stand-ins are min(estimate before, mean of the hold's last 1 s).

    A window of g, an event (one block at 16 g, above 8 x), then 6 quiet blocks (1.5 s) at
    g / 4 (the road got smoother under the hold): the 7 held blocks are dropped and stand
    in at g / 4, so the plain window is (9 g + 7 g / 4) / 16; as shipped (0) they stand in
    at g (the window stays g). Quiet blocks at 2 g (ringing above the road) stand in at g
    either way.
    """
    table = re.ResponseTable(np.array([300.0, 3000.0]), np.array([2.0, 40.0]),
                             np.ones((2, 2, 1)), np.ones((2, 2, 1)))
    g = 64e-6
    for lower, quiet, want in ((1.0, 0.25, (9 + 7 / 4) / 16), (0.0, 0.25, 1.0),
                               (1.0, 2.0, 1.0)):
        est = re.RoadEstimator(table, 1, 1e-3, params(event_classes=1.5, rise_window_s=1.0,
                                                      event_lower_end=lower))
        for x in [g] * 16 + [16 * g] + [quiet * g] * 6:
            est.push_block(x)
        assert est.events == 1 and est.gq == pytest.approx(want * g, rel=1e-12)


def test_a_long_window_shorter_than_the_window_is_refused():
    with pytest.raises(ValueError, match='long_window_s: must be >= window_s'):
        params(long_window_s=2.0)


def test_event_lower_end_is_zero_or_one():
    with pytest.raises(ValueError, match='event_lower_end: expected 0 or 1, got 0.5'):
        params(event_lower_end=0.5)


# --- scheduler ----------------------------------------------------------------------------

C_MIN, C_MAX = 500.0, 2000.0


def flat(c):
    return curves.MultipointCurve(C_MIN, C_MAX, V, [c] * len(V))


def flat_set(value=1000.0):
    """One constant curve: c known in advance, so a signal amplitude sets the estimate."""
    return CurveSet(('D',), (50.0,), ((flat(value),),), default_grade='D')


def drive_gq(table, c, u, g, n):
    """Deflection and v_d samples (n,) whose block estimate is exactly g (m^3)."""
    kd, kv = np.empty(1), np.empty(1)
    table.lookup(c, u, kd, kv)
    sign = np.where(np.arange(n) % 2 == 0, 1.0, -1.0)
    return math.sqrt(g * kd[0]) * sign, math.sqrt(g * kv[0]) * sign


def run_blocks(sched, table, gq_blocks, u, dt, c):
    """Feed one block per entry of gq_blocks at speed u; return switch count per block."""
    n = sched.estimator.n_block
    out = np.empty(1)
    k = 0
    counts = []
    for g in gq_blocks:
        d, v = drive_gq(table, c, u, g, n)
        for i in range(n):
            t = k * dt
            sched.set_speed(t, u)
            sched.command(t, d[i:i + 1], v[i:i + 1], out)
            k += 1
        counts.append(sched.switches)
    return counts


@pytest.mark.slow
def test_hysteresis_bounds_switches_on_a_class_boundary():
    """On the C/D boundary the switch count stays bounded: at most 60 / dwell_s per minute.

    The block estimates scatter about the boundary (lognormal, 0.3 class units); without
    hysteresis or dwell the class would flip at almost every block.
    """
    plant, dt = load_plant('quarter_car')
    table = re.response_table(plant)
    cset = CurveSet(('C', 'D'), (50.0,), ((flat(1000.0),), (flat(1000.0),)),
                    default_grade='D')
    rng = np.random.default_rng(11)
    boundary = 2.0 * 256e-6
    minutes = 3.0
    n_blocks = int(minutes * 60 / 0.25)
    blocks = boundary * 4.0 ** rng.normal(0.0, 0.3, n_blocks)
    p = params(dwell_s=5.0)
    sched = re.RoadScheduler(cset, table, 1, dt, p)
    counts = run_blocks(sched, table, blocks, 50 / 3.6, dt, 1000.0)
    assert counts[-1] <= 60.0 / p.dwell_s * minutes + 1
    # Without hysteresis and dwell the same sequence switches far more often.
    raw = re.RoadScheduler(cset, table, 1, dt, params(hysteresis=0.0, dwell_s=0.0,
                                                      window_s=0.25))
    assert run_blocks(raw, table, blocks, 50 / 3.6, dt, 1000.0)[-1] > 3 * counts[-1]


def test_estimate_within_the_hysteresis_band_never_switches():
    plant, dt = load_plant('quarter_car')
    table = re.response_table(plant)
    cset = CurveSet(('C', 'D', 'E'), (50.0,), ((flat(900.0),), (flat(900.0),),
                                               (flat(900.0),)), default_grade='D')
    # q wanders in D's band widened by less than h: after the first class, no switch.
    q = 3.0 + np.random.default_rng(3).uniform(-0.5 - 0.14, 0.5 + 0.14, 400)
    sched = re.RoadScheduler(cset, table, 1, dt, params(hysteresis=0.15, window_s=0.25,
                                                        dwell_s=0.0))
    counts = run_blocks(sched, table, 16e-6 * 4.0 ** np.concatenate(([3.0], q)),
                        50 / 3.6, dt, 900.0)
    assert counts[-1] == counts[0] and sched.grade == 'D'


def _first_block(counts, after):
    """Index (from ``after``) of the first block whose switch count exceeds the one before."""
    return next(j for j in range(after, len(counts)) if counts[j] > counts[after - 1]) - after


@pytest.mark.parametrize('rise', [0.0, 1.0])
def test_a_rise_is_seen_within_the_short_window_a_fall_only_by_the_window(rise):
    """A step D -> E (Gq x 4) and back, noise-free: the blocks at which the class changes.

    Closed forms of the window means: j blocks into E, the 16-block window mean is
    Gq_D (1 + 3 j / 16), and it crosses D's widened band edge (q = 3.65, a factor
    4^0.65) at the first j with 1 + 3 j / 16 >= 4^0.65; the 4-block rise mean is
    Gq_D (1 + 3 j / 4) and crosses 3.5 + rise_margin first at 1 + 3 j / 4 >= 4^0.85.
    Back to D, the window mean Gq_D (4 - 3 j / 16) must fall below E's band (q < 3.35);
    the rise mean falls sooner but never moves the class down.
    """
    plant, dt = load_plant('quarter_car')
    table = re.response_table(plant)
    cset = CurveSet(('C', 'D', 'E'), (50.0,), ((flat(900.0),),) * 3, default_grade='D')
    p = params(dwell_s=0.0, rise_window_s=rise, rise_margin=0.35)
    sched = re.RoadScheduler(cset, table, 1, dt, p)
    g_d = 16e-6 * 4.0 ** 3
    blocks = [g_d] * 20 + [4 * g_d] * 20 + [g_d] * 30
    counts = run_blocks(sched, table, blocks, 50 / 3.6, dt, 900.0)
    assert counts[19] == 0 and sched.grade == 'D'
    j_window = next(j for j in range(1, 17) if 1 + 3 * j / 16 >= 4 ** 0.65)
    j_rise = next(j for j in range(1, 5) if 1 + 3 * j / 4 >= 4 ** 0.85)
    # Block j of E is entry 20 + j - 1.
    up = _first_block(counts, 20) + 1
    assert up == (j_rise if rise else j_window) and counts[39] == 1
    j_down = next(j for j in range(1, 17) if 4 - 3 * j / 16 < 4 ** 0.35)
    assert _first_block(counts, 40) + 1 == j_down and counts[-1] == 2


def test_an_estimate_beyond_h_takes_the_roughest_class_not_the_default():
    plant, dt = load_plant('quarter_car')
    table = re.response_table(plant)
    cset = CurveSet(('B', 'E'), (50.0,), ((flat(600.0),), (flat(1800.0),)),
                    default_grade='B')
    beyond_h = 16e-6 * 4.0 ** 10  # beyond H even if the commanded c is misjudged 4-fold
    for last, grade in ((beyond_h, 'E'), (1e-6, 'B')):  # below B: the default
        sched = re.RoadScheduler(cset, table, 1, dt, params(window_s=0.5, dwell_s=0.0))
        run_blocks(sched, table, [64e-6] * 3 + [last] * 4, 50 / 3.6, dt, 1800.0)
        assert sched.fallback == 'out_of_range' and sched.grade == grade


def test_oracle_and_fallbacks_reach_their_curves():
    plant, dt = load_plant('quarter_car')
    table = re.response_table(plant)
    rng = np.random.default_rng(4)
    rows = tuple(tuple(curves.MultipointCurve(C_MIN, C_MAX, V, rng.uniform(C_MIN, C_MAX, 8))
                       for _ in range(2)) for _ in range(3))
    cset = CurveSet(('C', 'D', 'E'), (30.0, 90.0), rows, default_grade='D',
                    default_speed_kmh=30.0)
    sched = re.RoadScheduler(cset, table, 2, dt, params(blend_s=0.5), oracle='E')
    out = np.empty(2)
    v = np.array([0.1, -0.2])
    d = np.zeros(2)
    for k in range(1000):
        sched.set_speed(k * dt, 60 / 3.6)
        sched.command(k * dt, d, v, out)
    sched.command(1.0, d, v, out)
    want = 0.5 * (rows[2][0](v) + rows[2][1](v))
    np.testing.assert_allclose(out, want, atol=1e-9)
    assert sched.grade == 'E' and sched.fallback == 'none'
    # The speed stops: after the timeout and a blend time, the default curve at its speed.
    for k in range(1001, 2200):
        sched.command(k * dt, d, v, out)
    assert sched.fallback == 'speed_stale' and sched.grade == 'D'
    np.testing.assert_allclose(out, rows[1][0](v), atol=1e-9)
    assert sched.status()['road_switches'] == sched.switches == 2


def test_warmup_then_out_of_range_fall_back_to_the_default():
    plant, dt = load_plant('quarter_car')
    table = re.response_table(plant)
    cset = CurveSet(('B', 'E'), (50.0,), ((flat(600.0),), (flat(1800.0),)),
                    default_grade='E')
    sched = re.RoadScheduler(cset, table, 1, dt, params(window_s=0.5, dwell_s=0.0))
    run_blocks(sched, table, [64e-6], 50 / 3.6, dt, 1800.0)
    assert sched.fallback == 'warmup' and sched.grade == 'E'
    run_blocks(sched, table, [64e-6] * 3, 50 / 3.6, dt, 1800.0)
    assert sched.fallback == 'none' and sched.grade == 'B'
    # Class A (q < 0.5) is outside B-H: the default curve, reported.
    run_blocks(sched, table, [4e-6] * 6, 50 / 3.6, dt, 600.0)
    assert sched.fallback == 'out_of_range' and sched.grade == 'E'


def _bound_set():
    rng = np.random.default_rng(9)
    rows = tuple(tuple(curves.MultipointCurve(C_MIN, C_MAX, V, rng.uniform(C_MIN, C_MAX, 8))
                       for _ in range(3)) for _ in range(4))
    return CurveSet(('B', 'C', 'D', 'E'), (30.0, 60.0, 90.0), rows, default_grade='D')


_TABLE = {}


def _table():
    if 'qc' not in _TABLE:
        _TABLE['qc'] = re.response_table(load_plant('quarter_car')[0])
    return _TABLE['qc']


speeds = st.one_of(st.floats(-50.0, 60.0), st.just(math.nan), st.just(math.inf),
                   st.none())  # None: no speed message this step (it may go stale)


@settings(max_examples=60, deadline=None)
@given(steps=st.lists(st.tuples(speeds, st.floats(-12.0, 4.0), st.booleans(),
                                st.floats(-0.6, 0.6)), min_size=5, max_size=120),
       oracle=st.sampled_from([None, None, 'B', 'E', 'H', 'A']))
def test_commands_stay_in_range_and_steps_within_the_blend_bound(steps, oracle):
    """Whatever speeds and estimates arrive, c in [c_min, c_max] and the step bound holds.

    Each step: a speed (m/s, maybe missing), a log10 amplitude of the deflection (so the
    estimate ranges from below A to beyond H), whether v_d repeats the previous sample and
    the new v_d. Where v_d repeats, the command step is at most dt / blend_s times the
    spread of the cells weighted before or after.
    """
    cset = _bound_set()
    dt = 0.01
    p = params(block_s=0.02, window_s=0.04, dwell_s=0.0, blend_s=0.1, speed_timeout_s=0.03,
               hysteresis=0.1, rise_window_s=0.02)
    sched = re.RoadScheduler(cset, _table(), 2, dt, p)
    if oracle == 'A':
        oracle = None
    sched.set_oracle(oracle)
    out = np.empty(2)
    prev_c = None
    v = np.array([0.1, -0.1])
    probe = np.linspace(-0.5, 0.5, 21)
    for k, (speed, amp, repeat, v_new) in enumerate(steps):
        t = k * dt
        if speed is not None:
            sched.set_speed(t, speed)
        if not repeat:
            v = np.array([v_new, -0.5 * v_new])
        w_before = sched.w.copy()
        c = sched.command(t, 10.0 ** amp * np.array([1.0, -1.0]), v, out).copy()
        # command() uses w_before and then moves the weights once.
        assert np.all(c >= C_MIN) and np.all(c <= C_MAX)
        w_after = sched.w
        assert np.all(w_after >= -1e-12) and abs(w_after.sum() - 1.0) < 1e-9
        assert 0.5 * np.abs(w_after - w_before).sum() <= dt / p.blend_s + 1e-12
        mask = (w_before > 0) | (w_after > 0)
        step = np.abs(cset.evaluate(w_after, probe) - cset.evaluate(w_before, probe))
        assert np.all(step <= dt / p.blend_s * cset.spread(probe, mask) + 1e-6)
        if repeat and prev_c is not None:
            assert np.all(np.abs(c - prev_c[0]) <= dt / p.blend_s * cset.spread(
                v, prev_c[1]) + 1e-6)
        prev_c = (c, mask.copy())
        assert sched.fallback in re.FALLBACK_REASONS and sched.grade in cset.grades


def test_schedule_params_refuse_bad_values():
    with pytest.raises(ValueError, match='blend_s'):
        params(blend_s=0.0)
    with pytest.raises(ValueError, match='hysteresis'):
        params(hysteresis=0.6)
    with pytest.raises(ValueError, match='missing'):
        re.ScheduleParams.from_params({'block_s': 0.25})
    with pytest.raises(ValueError, match='rise_window_s'):
        params(rise_window_s=5.0)


def test_a_caller_evaluating_the_live_curve_itself_gets_the_same_commands():
    """What a node's guard does: laws.commands on sched.packed, then observe()."""
    cset = _bound_set()
    dt = 0.01
    p = params(block_s=0.02, window_s=0.04, dwell_s=0.0, blend_s=0.1)
    a = re.RoadScheduler(cset, _table(), 2, dt, p)
    b = re.RoadScheduler(cset, _table(), 2, dt, p)
    rng = np.random.default_rng(12)
    out_a, out_b = np.empty(2), np.empty(2)
    zeros = np.zeros(2)
    for k in range(300):
        t = k * dt
        speed = 10.0 + 15.0 * math.sin(0.02 * k)
        defl = rng.normal(0, 10.0 ** rng.uniform(-3, -1), 2)
        v = rng.normal(0, 0.2, 2)
        for s in (a, b):
            s.set_speed(t, speed)
        a.command(t, defl, v, out_a)
        laws.commands(laws.CURVE, b.packed, v, zeros, zeros, zeros, C_MIN, C_MAX, out_b)
        b.observe(t, defl, v, out_b)
        assert np.array_equal(out_a, out_b)
    assert a.switches == b.switches and a.switches > 0


# ------------------------------------------------------------ the continuous schedule

def _two_cells(lo=600.0, hi=1800.0, grades=('C', 'D')):
    return CurveSet(grades, (50.0,), ((flat(lo),), (flat(hi),)), default_grade=grades[-1])


def _settle(sched, table, gq, n_blocks, c=1000.0):
    """Feed blocks whose estimate is exactly gq: signals and the damping c they assume."""
    n = sched.estimator.n_block
    d, v = drive_gq(table, c, 50 / 3.6, gq, n)
    cc = np.array([c])
    for k in range(n_blocks * n):
        t = k * 1e-3
        sched.set_speed(t, 50 / 3.6)
        sched.observe(t, d[k % n:k % n + 1], v[k % n:k % n + 1], cc)


@pytest.mark.parametrize('q, want', [
    (2.01, 612.0), (2.25, 900.0), (2.5, 1200.0), (2.9, 1680.0),  # between: linear in q
    (0.2, 600.0), (-1.0, 600.0),   # smoother than the set (class A): the smoothest cell
    (6.0, 1800.0)])                # rougher than the set: the roughest
def test_the_command_between_two_cells_is_linear_in_log_gq(q, want):
    """A road at class coordinate q: the blend of the flat C (600) and D (1800) cells.

    Noise-free blocks of exactly Gq = 16e-6 4^q: after the window and the blend time the
    command is ``600 + 1200 (q - 2)`` on [2, 3], clamped to the end cells outside.
    """
    plant, dt = load_plant('quarter_car')
    table = re.response_table(plant)
    sched = re.RoadScheduler(_two_cells(), table, 1, dt, params(q_rate=2.0, window_s=1.0))
    _settle(sched, table, 16e-6 * 4.0 ** q, 40)
    out = sched.cset.evaluate(sched.w, np.array([0.1]))
    assert out[0] == pytest.approx(want, abs=1e-6)
    assert sched.q == pytest.approx(q, abs=1e-9)
    # The class stays for reporting: the ISO class of q, even outside the set.
    assert sched.grade == re.GRADES[min(max(int(math.floor(q + 0.5)), 0), 7)]
    assert sched.fallback == ('below_set' if q < 2 else 'above_set' if q > 3 else 'none')


def test_the_scheduling_variable_moves_at_most_q_rate():
    plant, dt = load_plant('quarter_car')
    table = re.response_table(plant)
    rate = 0.5
    sched = re.RoadScheduler(_two_cells(), table, 1, dt, params(q_rate=rate, window_s=0.25))
    n = sched.estimator.n_block
    cc = np.array([1000.0])  # the damping the signals assume (the estimate is exact)
    qs = []
    for b, q in enumerate([2.0] * 4 + [5.0] * 40):
        d, vd = drive_gq(table, 1000.0, 50 / 3.6, 16e-6 * 4.0 ** q, n)
        for i in range(n):
            t = (b * n + i) * dt
            sched.set_speed(t, 50 / 3.6)
            sched.observe(t, d[i:i + 1], vd[i:i + 1], cc)
            qs.append(sched.q)
    steps = np.diff(np.array(qs)[5 * n:])
    assert np.all(np.abs(steps) <= rate * dt * (1 + 1e-9))
    assert qs[-1] == pytest.approx(5.0)  # 3 classes at 0.5 class/s: there after 6 s


def test_a_dropped_event_lets_the_older_blocks_leave_the_window_on_time():
    """The estimate before an event stands in for its blocks: the window moves on in time.

    Window [g x 8, 2 g x 8] (1.5 g); an event (one high block, 6 quiet ones) is dropped and
    its 7 blocks enter as 1.5 g each, so the 7 oldest blocks (g) leave as they would have:
    (g + 8 x 2 g + 7 x 1.5 g) / 16, not the 1.5 g of a window held still.
    """
    p = params(event_classes=1.5, event_hold_s=1.5, event_max_s=1.0, window_s=4.0)
    est = re.RoadEstimator(None, 1, 1e-3, p)
    g = 64e-6
    for x in [g] * 8 + [2 * g] * 8:
        est.push_block(x)
    assert est.gq == pytest.approx(1.5 * g)
    for x in [100 * g] + [2 * g] * 6:
        est.push_block(x)
    assert est.events == 1 and est.excluded == 7
    assert est.gq == pytest.approx((1 + 16 + 7 * 1.5) * g / 16)
    est.push_block(2 * g)
    assert est.gq == pytest.approx((16 + 7 * 1.5 + 2) * g / 16)


def test_a_hold_that_ends_above_the_window_is_the_road_not_an_event():
    """A rise only its first block of which clears event_classes is the road if it lasts.

    The truck's cabin mounts follow a rougher road over seconds: one block 10 x the window
    opens an event, the next six (the hold) are 3 x, not high. Their last rise window
    (4 blocks of 1 s) lies log4 3 = 0.79 class above the window, beyond half of
    event_classes (0.75, a factor 2^1.5 = 2.83): the window restarts at that level (3 g),
    the held blocks enter with the high one replaced by it: 3 g exactly. Quiet blocks
    2.5 x the window (0.66 class, a pothole's ringing) end an event as before.
    """
    p = params(event_classes=1.5, event_hold_s=1.5, event_max_s=1.0, window_s=4.0,
               rise_window_s=1.0)
    for after, events, gq in ((3.0, 0, 3.0), (2.5, 1, 1.0)):
        est = re.RoadEstimator(None, 1, 1e-3, p)
        g = 64e-6
        for _ in range(16):
            est.push_block(g)
        for x in [10 * g] + [after * g] * 6:
            est.push_block(x)
        assert est.events == events and est.restarts == 1 - events
        assert est.gq == pytest.approx(gq * g)


def test_an_isolated_event_stays_out_of_the_estimate_a_lasting_change_does_not():
    """Blocks of one class, then a burst: short bursts are dropped, long ones enter.

    A burst of 2 high blocks (0.5 s) followed by the hold (1.5 s = 6 blocks) never reaches
    the window: the estimate stays Gq exactly. A rise lasting longer than event_max_s
    (4 blocks) is the road: the window restarts from the held blocks (their mean, 2 classes
    up at once, not diluted by the 11 older blocks) and forgets the restart a window later.
    """
    table = None
    p = params(event_classes=1.5, event_hold_s=1.5, event_max_s=1.0, window_s=4.0)
    est = re.RoadEstimator(table, 1, 1e-3, p)
    g = 64e-6
    for _ in range(16):
        est.push_block(g)
    assert est.gq == pytest.approx(g)
    for x in [100 * g, 30 * g] + [g] * 6:
        est.push_block(x)
    assert est.gq == pytest.approx(g) and est.events == 1 and est.excluded == 8
    for x in (16 * g, 8 * g, 16 * g, 20 * g, 16 * g):  # 4 high (8 g is not above 8 g)
        est.push_block(x)
    assert est.restarts == 0 and est.gq == pytest.approx(g)
    est.push_block(12 * g)  # 5 high blocks > 4: the road changed
    assert est.events == 1 and est.restarts == 1 and est.gq == pytest.approx(88 * g / 6)
    for _ in range(10):  # the restart's 10 stand-ins leave, the 6 held blocks stay
        est.push_block(g)
    assert est.gq == pytest.approx((88 + 10) * g / 16)


def _unit_estimator(**kw):
    table = re.ResponseTable(np.array([300.0, 3000.0]), np.array([2.0, 40.0]),
                             np.ones((2, 2, 1)), np.ones((2, 2, 1)))
    return re.RoadEstimator(table, 1, 1e-3, params(event_classes=1.5, rise_window_s=1.0,
                                                   event_lower_end=1.0, **kw))


def _feed(est, blocks):
    """Push (g, energy) pairs, the jolt flag from the estimator's own energy window."""
    for g, e in blocks:
        est.push_block(g, est.jolt_ratio(e))


def test_a_jolt_that_ends_soon_is_kept_out_with_its_ringing():
    """event_jolt 6: two blocks 20 x the window's increment energy, then 1.75 s quiet.

    A window of g (energy 1); a pothole's two blocks at 2.5 g (below an event: 8 x) with
    energy 20 (a jolt), then 7 blocks of ringing at 1.5 g, energy 1: the second ends the
    jolt and begins the hold (event_hold_s, 6 blocks). The jolt's blocks and the first
    quiet one are replaced by g and the ringing dropped: the window is g exactly. With
    event_jolt 0 the plain window is (7 g + 2 x 2.5 g + 7 x 1.5 g) / 16 = 1.40625 g.
    """
    g = 64e-6
    blocks = [(g, 1.0)] * 16 + [(2.5 * g, 20.0)] * 2 + [(1.5 * g, 1.0)] * 7
    for jolt, want, events in ((6.0, 1.0, 1), (0.0, 1.40625, 0)):
        est = _unit_estimator(event_jolt=jolt)
        _feed(est, blocks)
        assert est.events == events and est.jolts == events
        assert est.gq == pytest.approx(want * g, rel=1e-12)


def test_a_third_axle_inside_the_hold_restarts_its_quiet_time():
    """A jolt block 0.5 s into the hold (the truck's rear axle at 30 km/h): held 1.5 s more.

    After the first jolt (1 block) 2 quiet blocks (the second ends it), a jolt block, then 5
    quiet blocks: the hold is still open (2 held, the jolt's block and the first quiet one
    replaced by g); the sixth quiet block ends it: 8 held blocks dropped, the window g.
    """
    g = 64e-6
    est = _unit_estimator(event_jolt=6.0)
    _feed(est, [(g, 1.0)] * 16 + [(2 * g, 20.0)] + [(1.5 * g, 1.0)] * 2 + [(2 * g, 20.0)]
          + [(1.5 * g, 1.0)] * 5)
    assert (est.jolts, est.events, est.excluded) == (1, 0, 2)
    assert est.gq == pytest.approx(g, rel=1e-12)
    _feed(est, [(1.5 * g, 1.0)])
    assert est.events == 1 and est.excluded == 2 + 8
    assert est.gq == pytest.approx(g, rel=1e-12)


def test_a_jolt_that_lasts_is_the_road():
    """Jolt blocks for longer than event_jolt_max_s (0.75 s = 3 blocks): they all stay.

    Four blocks at 2.5 g with energy 20, then the rougher road goes on at 2.5 g, energy
    20: no block is dropped, the window is the plain mean (12 g + 10 x 2.5 g) / 16 after
    10 such blocks, and once the energies' median has risen (half a window) no block is a
    jolt any more.
    """
    g = 64e-6
    est = _unit_estimator(event_jolt=6.0)
    _feed(est, [(g, 1.0)] * 16 + [(2.5 * g, 20.0)] * 10)
    assert est.events == 0 and est.jolts == 0
    assert est.gq == pytest.approx((6 + 10 * 2.5) / 16 * g, rel=1e-12)
    assert est.jolt_ratio(20.0) < 6.0


def test_jolts_through_the_samples_equal_the_series():
    """update() and estimate_series find the same jolt in v_d (a velocity step per damper).

    A quarter car on class C with a 50 mm pothole at 5 s: the per-sample estimator and the
    series agree block for block, and the pothole is a jolt (the series counts one).
    """
    plant, dt = load_plant('quarter_car')
    table = re.response_table(plant, block_s=0.25)
    scn = Scenario(road_grade='C', speed_kmh=50.0, duration=10.0, seed=7004, dt=dt)
    z = build_road(scn, plant)
    u = 50.0 / 3.6
    t = np.arange(z.shape[0]) * dt
    x = (t - 5.0) * u
    inside = (x >= 0) & (x <= 0.5)
    z[inside, 0] -= 0.05 * 0.5 * (1 - np.cos(2 * np.pi * x[inside] / 0.5))
    res = simulate_batch(plant, dt, z, laws.PASSIVE, np.array([[1200.0]]))
    d, v, c = res.deflection[0], res.v_d[0], res.command[0]
    sp = np.full(d.shape[0], u)
    p = params(event_classes=3.0, event_jolt=6.0)  # no level event: the jolt alone
    series = re.estimate_series(table, dt, p, d, v, c, sp)
    est = re.RoadEstimator(table, 1, dt, p)
    got = [est.gq for k in range(d.shape[0]) if est.update(d[k], v[k], c[k], sp[k])]
    np.testing.assert_allclose(got, series, rtol=1e-12)
    assert est.jolts == 1


def test_event_jolt_needs_events_and_a_ratio_above_one():
    with pytest.raises(ValueError, match='event_jolt: must be > event_jolt_end >= 1 with '
                       'event_classes on'):
        params(event_jolt=6.0)
    with pytest.raises(ValueError, match='event_jolt: must be > event_jolt_end'):
        params(event_classes=1.5, event_jolt=1.5)


def test_a_decaying_jolt_does_not_prolong_an_events_hold():
    """An event's block (16 g) with its jolt (energy 100), the next block still 15 x.

    The second block is the same jolt decaying, not a new one (its block before was not
    under event_jolt_end): the hold ends after 6 quiet blocks as without jolts.
    """
    g = 64e-6
    for jolt in (0.0, 6.0):
        est = _unit_estimator(event_jolt=jolt)
        _feed(est, [(g, 1.0)] * 16 + [(16 * g, 100.0), (1.5 * g, 15.0)] + [(1.5 * g, 1.0)] * 5)
        assert est.events == 1 and est.jolts == 0 and est.excluded == 7
        assert est.gq == pytest.approx(g, rel=1e-12)


def test_a_lasting_rise_forgets_the_old_roads_energies():
    """After the window restarts on a rougher road its energies begin no jolt.

    Five blocks at 16 g (events: then the road, the window restarts at 16 g), energies
    20 x the old road's; then two more such and two at 1.5 x: against the old road's
    energies that would be a jolt that ended (20, 20, 1.5, 1.5), its blocks dropped; the
    energies' window starts empty instead (no ratio until half a window came): no jolt,
    the window 16 g.
    """
    g = 64e-6
    est = _unit_estimator(event_jolt=6.0)
    _feed(est, [(g, 1.0)] * 16 + [(16 * g, 20.0)] * 5)
    assert est.restarts == 1
    _feed(est, [(16 * g, 20.0)] * 2 + [(16 * g, 1.5)] * 2)
    assert est.jolts == 0 and est.events == 0 and est.excluded == 0
    assert est.gq == pytest.approx(16 * g, rel=1e-12)


def test_a_road_that_gets_rougher_under_a_jolts_hold_enters_as_it_came():
    """A jolt's hold that ends half an event above the window: its blocks enter, no restart.

    Window of g, a jolt (one block, 20 x the energy), then 7 blocks at 4 g (the road got
    rougher under the hold; 4 g > 2^1.5 g): the jolt's block and the first 4 g block (the
    jolt ends at the second) stand in at g, the 6 held enter: (8 + 2 + 6 x 4) g / 16. An
    event's hold would restart the window at the hold's end.
    """
    g = 64e-6
    est = _unit_estimator(event_jolt=6.0)
    _feed(est, [(g, 1.0)] * 16 + [(2.5 * g, 20.0)] + [(4 * g, 1.0)] * 7)
    assert (est.jolts, est.events, est.restarts) == (1, 0, 0)
    assert est.gq == pytest.approx(34 / 16 * g, rel=1e-12)


def test_one_quiet_block_does_not_end_a_jolt():
    """Energies 20, 6, 11, 2.7, 9.5 x (the quarter car's B -> D): a rougher road, not a jolt.

    event_jolt 10, event_jolt_end 3, event_jolt_max_s 0.75 s (3 blocks): the block at 2.7 x
    is one under the end, the next is above again, so the jolt has 4 blocks above the end:
    the road. No block is dropped; the plain window is (11 g + 5 x 4 g) / 16.
    """
    g = 64e-6
    est = _unit_estimator(event_jolt=10.0, event_jolt_end=3.0, event_jolt_max_s=0.75)
    _feed(est, [(g, 1.0)] * 16 + [(4 * g, e) for e in (20.0, 6.0, 11.0, 2.7, 9.5)])
    assert est.jolts == 0 and est.events == 0 and est.excluded == 0
    assert est.gq == pytest.approx((11 + 5 * 4) / 16 * g, rel=1e-12)
