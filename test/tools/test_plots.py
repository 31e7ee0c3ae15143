"""analyze_bag --plot: each PNG is opened, and its axes hold (and show) the data.

Truths: the series the test put into the bag (read back from the figure's lines), the
curve's breakpoints (the curve line passes through them), the history CSV's rows, and
the PNG's pixels (the lines' colours appear inside each axes' box).
"""

import sys

import numpy as np
import pytest

from damper_control import bag
from damper_control.cli import analyze_bag
from damper_control.core import metrics
from damper_control.tools.inproc import run_inproc
from damper_control.tools.run_bag import write_run_bag
from sim_plant.scenario import default_curve_path, Scenario

mpl = pytest.importorskip('matplotlib')
from matplotlib import colors as mcolors, image as mimage  # noqa: E402, I100 (skippable)

from damper_control.tools import plots  # noqa: E402


def _shows(png, fig, ax, color, tol=0.08):
    """Whether pixels of ``color`` appear in ``ax``'s box of the saved PNG."""
    img = mimage.imread(png)[..., :3]
    h = img.shape[0]
    assert (img.shape[1], h) == tuple(int(round(x)) for x in fig.get_size_inches() * 100)
    box = ax.get_window_extent(fig.canvas.get_renderer()) if hasattr(
        fig.canvas, 'get_renderer') else ax.get_window_extent()
    x0, x1 = int(box.x0) + 2, int(box.x1) - 2
    y0, y1 = h - int(box.y1) + 2, h - int(box.y0) - 2
    patch = img[y0:y1, x0:x1]
    rgb = np.array(mcolors.to_rgb(color))
    return bool(np.any(np.all(np.abs(patch - rgb) < tol, axis=-1)))


@pytest.fixture(scope='module')
def runs(tmp_path_factory):
    d = tmp_path_factory.mktemp('plots')
    out = []
    for strategy in ('curve', 'skyhook'):
        path = write_run_bag(d / strategy, run_inproc(Scenario(duration=1.0, seed=5,
                                                               strategy=strategy)))
        out.append((str(path), bag.read_series(path)))
    return out


def test_accel_and_jerk(runs, tmp_path):
    fig = plots.accel_and_jerk(runs)
    (png,) = plots.write_figures(tmp_path, {'aj': fig})
    ax_a, ax_j = fig.axes
    for line, (label, s) in zip(ax_a.lines, runs):
        np.testing.assert_array_equal(line.get_xdata(), s['accel_t'])
        np.testing.assert_array_equal(line.get_ydata(), s['accel_linear'][:, 2])
        assert line.get_label() == label
    # jerk of the recorded acceleration: compare with a plain finite difference
    s = runs[0][1]
    jd = np.diff(s['accel_linear'][:, 2]) * 1000.0
    mid = ax_j.lines[0].get_ydata()[1:-1]
    np.testing.assert_allclose(mid, 0.5 * (jd[:-1] + jd[1:]), rtol=1e-9, atol=1e-9)
    for ax in (ax_a, ax_j):
        assert _shows(png, fig, ax, 'C0') and _shows(png, fig, ax, 'C1')
        assert not _shows(png, fig, ax, 'C4')  # a colour nobody drew is not found


def test_weighted_psd_peaks_where_the_signal_does(tmp_path):
    t = np.arange(20000) / 1000.0
    s = {'accel_t': t, 'accel_linear': np.column_stack(
        [np.zeros_like(t), np.zeros_like(t), np.sin(2 * np.pi * 6.0 * t)])}
    fig = plots.weighted_psd([('6 Hz sine', s)])
    (png,) = plots.write_figures(tmp_path, {'psd': fig})
    line = fig.axes[0].lines[0]
    assert line.get_xdata()[np.argmax(line.get_ydata())] == pytest.approx(6.0, abs=0.25)
    assert fig.axes[0].get_xscale() == 'log'
    assert _shows(png, fig, fig.axes[0], 'C0')


def test_weighted_psd_spans_the_iso_band_with_wk_and_marks():
    t = np.arange(20000) / 1000.0
    s = {'accel_t': t, 'accel_linear': np.column_stack(
        [np.zeros_like(t), np.zeros_like(t), np.random.default_rng(1).normal(size=t.size)])}
    fig = plots.weighted_psd([('noise', s)], marks={'wheel hop': 11.25})
    x = fig.axes[0].lines[0].get_xdata()
    assert x.min() >= 0.5 and x.max() <= 80.0
    assert fig.axes[0].get_xlim() == pytest.approx((0.5, 80.0))
    lo, hi = fig.axes[0].get_ylim()
    assert hi / lo < 1e8                        # decades of signal, not of filter numerics
    assert [ln.get_xdata()[0] for ln in fig.axes[0].lines[1:]] == [11.25]
    wk = fig.axes[1].lines[0]
    assert np.allclose(wk.get_ydata(), metrics.weighting_response('Wk', wk.get_xdata()))


@pytest.mark.slow
def test_transmissibility_of_a_sweep_has_the_body_resonance(tmp_path, capsys):
    # The quarter car's body mode is near 1.1 Hz (k_s = 20 kN/m, 400 kg: sqrt(k/m)/2 pi =
    # 1.13 Hz, a little lower with the tyre in series): the peak of |a_body / z_road|.
    scn = Scenario(duration=20.0, seed=1, strategy='passive_min', road='sweep',
                   sweep_f_start=0.5, sweep_f_end=5.0)
    path = write_run_bag(tmp_path / 'sweep', run_inproc(scn))
    out = tmp_path / 'figs'
    assert analyze_bag.main([str(path), '--plot', str(out)]) == 0
    assert (out / 'transmissibility.png').is_file()
    from sim_plant.road import build_road
    from sim_plant.scenario import load_scenario_plant
    plant, filled = load_scenario_plant(scn)
    road = build_road(filled, plant)[:20000, 0]
    s = bag.read_series(path)
    fig = plots.transmissibility([('sweep', s, road)], band=(0.5, 5.0))
    (png,) = plots.write_figures(tmp_path, {'t': fig})
    line = fig.axes[0].lines[0]
    f, h = line.get_xdata(), line.get_ydata()
    assert f.min() >= 0.5 and f.max() <= 5.0
    # |a/z| = w^2 |X/Z|: above the body mode the ratio rises as w^2 |H| ... its first peak
    # lies near the body mode, within the 0.25 Hz resolution of the 4 s Welch segments.
    low = f < 2.0
    assert f[low][np.argmax(h[low])] == pytest.approx(1.1, abs=0.3)
    assert _shows(png, fig, fig.axes[0], 'C0')


def test_command_over_the_curve(runs, tmp_path):
    from damper_control.core import curves
    curve, _ = curves.load_curve(default_curve_path('quarter_car'))
    label, s = runs[0]
    fig = plots.command_vs_velocity(label, s, curve)
    (png,) = plots.write_figures(tmp_path, {'cv': fig})
    pts, line = fig.axes[0].lines
    np.testing.assert_array_equal(pts.get_xdata(), s['velocity'].ravel())
    np.testing.assert_array_equal(pts.get_ydata(), s['command'].ravel())
    # the curve line passes through the file's breakpoints
    x, y = line.get_xdata(), line.get_ydata()
    np.testing.assert_allclose(np.interp(curve.velocities, x, y), curve.coefficients,
                               atol=60.0)
    assert _shows(png, fig, fig.axes[0], 'k', tol=0.05)
    # the breakpoints (within +-0.4 m/s) again, in an inset, where the run spans more
    (inset,) = fig.axes[0].child_axes
    lo, hi = inset.get_xlim()
    assert lo < min(curve.velocities) and max(curve.velocities) < hi
    main_lo, main_hi = fig.axes[0].get_xlim()
    assert hi - lo < 0.5 * (main_hi - main_lo)
    sizes = [len(li.get_xdata()) for li in inset.lines]
    assert sizes == [len(pts.get_xdata()), len(line.get_xdata())]
    # drawn as the main axes draw them: the commands as points, the curve as a line
    assert [(li.get_linestyle(), li.get_marker()) for li in inset.lines] == [
        (pts.get_linestyle(), pts.get_marker()), (line.get_linestyle(), line.get_marker())]
    assert inset.lines[0].get_linestyle() == 'None'


def test_histograms_count_every_sample(runs, tmp_path):
    fig = plots.histograms(runs)
    (png,) = plots.write_figures(tmp_path, {'h': fig})
    ax_t, ax_c = fig.axes
    assert len(ax_t.patches) == len(ax_c.patches) == 2
    for ax, key in ((ax_t, 'position'), (ax_c, 'command')):
        assert _shows(png, fig, ax, 'C0') and _shows(png, fig, ax, 'C1')
        for patch, (_, s) in zip(ax.patches, runs):
            # A step histogram's outline: (e0, 0), (e0, c0), (e1, c0), (e1, c1), ...
            xy = patch.get_xy()
            counts, edges = xy[1:-1:2, 1], np.unique(xy[:, 0])
            data = np.asarray(s[key]).ravel()
            assert counts.sum() == data.size  # every sample, once
            assert edges[0] == data.min() and edges[-1] == data.max()
            np.testing.assert_array_equal(counts, np.histogram(data, bins=edges)[0])


def test_convergence_from_a_history_csv(tmp_path):
    csv = tmp_path / 'h.csv'
    csv.write_text('iteration,phase,best_cost,nfev\n0,swarm,2.0,10\n1,swarm,1.5,20\n'
                   '2,polish,1.25,30\n')
    fig = plots.convergence([('run', csv)])
    (png,) = plots.write_figures(tmp_path, {'c': fig})
    line = fig.axes[0].lines[0]
    assert line.get_xdata().tolist() == [10, 20, 30]
    assert line.get_ydata().tolist() == [2.0, 1.5, 1.25]
    assert _shows(png, fig, fig.axes[0], 'C0')
    (tmp_path / 'bad.csv').write_text('a,b\n1,2\n')
    with pytest.raises(ValueError, match='not an optimize_curve history'):
        plots.read_history(tmp_path / 'bad.csv')


@pytest.mark.slow
def test_cli_writes_every_figure(runs, tmp_path, capsys):
    out = tmp_path / 'figs'
    hist = str(default_curve_path('quarter_car')).replace('.yaml', '.history.csv')
    assert analyze_bag.main([runs[0][0], runs[1][0], '--plot', str(out),
                             '--history', hist]) == 0
    names = sorted(p.name for p in out.iterdir())
    assert names == ['accel_jerk.png', 'command_vs_velocity_curve.png',
                     'command_vs_velocity_skyhook.png', 'convergence.png', 'histograms.png',
                     'weighted_psd.png']
    for p in out.iterdir():
        assert mimage.imread(p).shape[2] in (3, 4)
    before = {p.name: p.stat().st_mtime_ns for p in out.iterdir()}
    capsys.readouterr()
    # a second run into the same place is refused, and replaces nothing ...
    assert analyze_bag.main([runs[0][0], '--plot', str(out)]) == 1
    assert '--overwrite' in capsys.readouterr().err
    assert {p.name: p.stat().st_mtime_ns for p in out.iterdir()} == before
    # ... unless asked; a missing directory is created
    assert analyze_bag.main([runs[0][0], '--plot', str(out), '--overwrite']) == 0
    assert analyze_bag.main([runs[0][0], '--plot', str(tmp_path / 'a' / 'b')]) == 0
    assert (tmp_path / 'a' / 'b' / 'accel_jerk.png').is_file()


def test_figure_names_follow_the_runs():
    assert plots.run_names(['runs/curve_d', 'runs/sh_d']) == ['curve_d', 'sh_d']
    assert plots.run_names(['runs/cmin/seed_101', 'runs/curve/seed_101']) == [
        'cmin_seed_101', 'curve_seed_101']
    assert plots.run_names(['a/x y', 'a/x y']) == ['a_x_y', 'a_x_y_2']


def test_the_narrowest_jerk_is_drawn_on_top(runs):
    fig = plots.accel_and_jerk(runs)
    ax_j = fig.axes[1]
    p2p = [np.ptp(line.get_ydata()) for line in ax_j.lines]
    z = [line.get_zorder() for line in ax_j.lines]
    # skyhook's switching jerk is far wider than the curve's: the curve's trace lies above
    assert p2p[1] > p2p[0] and z[0] > z[1]


def test_the_velocity_axis_shows_where_the_curve_lives():
    from damper_control.core import curves
    curve, _ = curves.load_curve(default_curve_path('quarter_car'))
    rng = np.random.default_rng(3)
    v = np.concatenate([rng.normal(0.0, 0.1, (2000, 1)), [[3.0], [-3.0]]])
    lo, hi = plots.velocity_range(v, curve)
    # the breakpoints are inside, the two outliers of 3 m/s are not
    assert lo < min(curve.velocities) and hi > max(curve.velocities)
    assert -1.0 < lo and hi < 1.0
    fig = plots.command_vs_velocity('r', {'velocity': v, 'command': np.ones_like(v)}, curve)
    assert fig.axes[0].get_xlim() == pytest.approx((lo, hi))
    assert '2 samples beyond the axis' in fig.axes[0].get_xlabel()


def test_without_matplotlib_the_tool_says_how_to_install_it(runs, tmp_path, capsys,
                                                            monkeypatch):
    monkeypatch.setitem(sys.modules, 'matplotlib', None)
    assert analyze_bag.main([runs[0][0], '--plot', str(tmp_path / 'f')]) == 1
    err = capsys.readouterr().err
    assert 'pip install' in err and 'plots' in err
    assert not (tmp_path / 'f').exists()
