"""Figures of recorded runs (PNG, matplotlib): the paper's Fig. 6/7, 9/10, 11, histograms.

matplotlib is an optional extra (``pip install .[plots]``; the Makefile's venv has it).
Every function takes decoded series (:func:`damper_control.bag.read_series`) and returns
the :class:`matplotlib.figure.Figure` it drew (its axes hold the plotted data);
:func:`write_figures` saves them as PNG files. No bag reading here.
"""

from __future__ import annotations

import csv
from pathlib import Path
import re

import numpy as np

from damper_control.core import metrics
from damper_control.core.fileio import new_file_mode

INSTALL_HINT = ("the figures need matplotlib: pip install 'damper_control[plots]' (or pip "
                'install matplotlib; make venv installs it)')


class PlotsUnavailable(RuntimeError):
    """matplotlib is not installed: the message says how to install it."""


def _pyplot():
    """Return matplotlib's Figure class (Agg backend); PlotsUnavailable without it."""
    try:
        import matplotlib
    except ImportError:
        raise PlotsUnavailable(INSTALL_HINT) from None
    matplotlib.use('Agg')
    from matplotlib.figure import Figure
    return Figure


def figure_class():
    """Return matplotlib's Figure class (Agg backend) for a figure drawn elsewhere."""
    return _pyplot()


def require():
    """Check that matplotlib is there (PlotsUnavailable naming the install otherwise)."""
    _pyplot()


def _fs(t):
    return 1.0 / float(np.median(np.diff(t)))


def accel_and_jerk(runs):
    """Body heave acceleration and jerk against time, runs overlaid (Fig. 9 and 10).

    ``runs``: ``[(label, series)]``. Two axes: acceleration (m/s^2), jerk (m/s^3).
    """
    fig = _pyplot()(figsize=(8, 6))
    ax_a, ax_j = fig.subplots(2, 1, sharex=True)
    drawn = []
    for label, s in runs:
        t = np.asarray(s['accel_t'])
        a = np.asarray(s['accel_linear'])[:, 2]
        ax_a.plot(t, a, label=label, linewidth=0.8)
        j = metrics.jerk(a, _fs(t))
        drawn.append((ax_j.plot(t, j, label=label, linewidth=0.8)[0],
                      metrics.peak_to_peak(j) if j.size else 0.0))
    # The widest traces below, the narrowest on top: a switching law's jerk would hide c_min's.
    for axes_lines in (ax_a.lines, [d[0] for d in drawn]):
        order = np.argsort([-d[1] for d in drawn], kind='stable')
        for rank, i in enumerate(order):
            axes_lines[i].set_zorder(2.0 + 0.01 * rank)
    ax_a.set_ylabel('body acceleration (m/s$^2$)')
    ax_j.set_ylabel('jerk (m/s$^3$)')
    ax_j.set_xlabel('time (s)')
    ax_a.legend(loc='upper right', fontsize='small')
    fig.suptitle('Body heave acceleration and jerk')
    return fig


# ISO 2631-1's band for health and comfort (Hz): the PSD figure is drawn over it.
ISO_BAND = (0.5, 80.0)


def mark_frequencies(ax, marks):
    """Draw ``marks`` ``{label: f (Hz)}`` on ``ax`` as labelled vertical dotted lines."""
    for name, f in (marks or {}).items():
        ax.axvline(f, color='grey', linestyle=':', linewidth=0.9)
        ax.annotate(name, (f, 1.0), xycoords=('data', 'axes fraction'), rotation=90,
                    va='top', ha='right', fontsize='x-small', color='grey')


def weighted_psd(runs, marks=None, band=ISO_BAND):
    """Welch PSD of the Wk-weighted heave acceleration, runs overlaid (Fig. 11), log-log.

    Drawn over ``band`` (Hz; ISO 2631-1's 0.5-80 Hz), with the Wk weighting's magnitude on a
    second axis and ``marks`` ``{label: f (Hz)}`` (e.g. the invariant frequencies) as
    vertical lines.
    """
    fig = _pyplot()(figsize=(8, 5))
    ax = fig.subplots()
    lo = np.inf
    hi = 0.0
    for label, s in runs:
        t = np.asarray(s['accel_t'])
        fs = _fs(t)
        f, p = metrics.welch_psd(metrics.weight(np.asarray(s['accel_linear'])[:, 2], fs), fs)
        keep = (f >= band[0]) & (f <= band[1]) & (p > 0)
        ax.loglog(f[keep], p[keep], label=label, linewidth=0.9)
        if keep.any():
            lo, hi = min(lo, float(p[keep].min())), max(hi, float(p[keep].max()))
    if hi > 0:
        # At most six decades below the peak: the band's floor, not the filter's numerics.
        ax.set_ylim(max(lo, hi * 1e-6) / 2, hi * 2)
    ax.set_xlim(*band)
    mark_frequencies(ax, marks)
    wk = ax.twinx()
    fw = np.geomspace(band[0], band[1], 200)
    wk.loglog(fw, metrics.weighting_response('Wk', fw), color='black', linestyle='--',
              linewidth=0.8, label='Wk')
    wk.set_ylabel('|Wk|')
    wk.legend(loc='lower left', fontsize='small')
    ax.set_xlabel('frequency (Hz)')
    ax.set_ylabel('Wk-weighted PSD ((m/s$^2$)$^2$/Hz)')
    ax.legend(fontsize='small')
    ax.set_title('Weighted PSD of the body acceleration (ISO 2631-1 band)')
    return fig


def transmissibility(runs, band=None):
    """Transmissibility from the road to the body heave acceleration, runs overlaid (Fig. 11).

    ``runs``: ``[(label, series, road)]`` with ``road`` ``(n,)`` the road height (m) under
    the first wheel at the samples of ``series['accel_t']``; ``band``: ``(f_lo, f_hi)`` Hz
    drawn (the sweep's). |H1| in (m/s^2)/m, log-log.
    """
    fig = _pyplot()(figsize=(8, 5))
    ax = fig.subplots()
    for label, s, road in runs:
        t = np.asarray(s['accel_t'])
        a = np.asarray(s['accel_linear'])[:, 2]
        n = min(a.size, np.asarray(road).size)
        f, h = metrics.transmissibility(np.asarray(road)[:n], a[:n], _fs(t))
        keep = (f > 0) & np.isfinite(h)
        if band is not None:
            keep &= (f >= band[0]) & (f <= band[1])
        ax.loglog(f[keep], h[keep], label=label, linewidth=0.9)
    ax.set_xlabel('frequency (Hz)')
    ax.set_ylabel('|body acceleration / road height| ((m/s$^2$)/m)')
    ax.legend(fontsize='small')
    ax.set_title('Transmissibility, road to body acceleration (sweep)')
    return fig


def command_vs_velocity(label, series, curve=None):
    """Commanded damping against v_d (every damper), over the curve (Fig. 6 and 7).

    ``curve``: a :mod:`damper_control.core.curves` curve (drawn as a line) or None.
    """
    fig = _pyplot()(figsize=(7, 5))
    ax = fig.subplots()
    v = np.asarray(series['velocity'])
    c = np.asarray(series['command'])
    n = min(v.shape[0], c.shape[0])
    lo, hi = velocity_range(v[:n], curve)
    if n and v.shape[1] and c.shape[1]:
        ax.plot(v[:n].ravel(), c[:n].ravel(), '.', markersize=2, alpha=0.4,
                label=f'{label}: commands')
    if curve is not None:
        # through the breakpoints themselves, where the curve has them: no corner cut
        knots = np.asarray(getattr(curve, 'velocities', ()), dtype=float)
        grid = np.union1d(np.linspace(lo, hi, 400), knots[(knots >= lo) & (knots <= hi)])
        ax.plot(grid, np.clip(curve(grid), curve.c_min, curve.c_max), '-', color='k',
                linewidth=1.5, label='curve')
    ax.set_xlim(lo, hi)
    zoom = breakpoint_range(curve)
    if zoom is not None and zoom[1] - zoom[0] < 0.5 * (hi - lo):
        # The curve's shape lives between its breakpoints, often a fraction of the v_d the
        # run covers: the same commands and curve again, over the breakpoints only.
        inset = ax.inset_axes([0.66, 0.38, 0.32, 0.45])
        for line in ax.lines:
            inset.plot(line.get_xdata(), line.get_ydata(), linestyle=line.get_linestyle(),
                       marker=line.get_marker(), markersize=line.get_markersize(),
                       alpha=line.get_alpha(), color=line.get_color(),
                       linewidth=line.get_linewidth())
        inset.set_xlim(*zoom)
        inset.set_title('its breakpoints', fontsize='small')
        inset.tick_params(labelsize='x-small')
    outside = int(np.sum((v[:n] < lo) | (v[:n] > hi)))
    ax.set_xlabel('damper velocity v$_d$ (m/s, extension +)'
                  + (f'; {outside} samples beyond the axis' if outside else ''))
    ax.set_ylabel('damping coefficient (N s/m)')
    # above the axes, where it covers neither the curve nor the commands
    ax.legend(fontsize='small', loc='lower left', bbox_to_anchor=(0.0, 1.0), ncol=2,
              frameon=False)
    fig.suptitle('Commanded damping over the damper velocity')
    return fig


def breakpoint_range(curve):
    """Return the v_d span of a curve's breakpoints padded by 15 %: ``(lo, hi)`` m/s or None."""
    knots = getattr(curve, 'velocities', None)
    knots = np.asarray(() if knots is None else knots, dtype=float)
    if knots.size < 2:
        return None
    pad = 0.15 * max(float(np.ptp(knots)), 1e-3)
    return float(knots.min()) - pad, float(knots.max()) + pad


def velocity_range(v, curve=None, share=0.995):
    """Return the v_d axis of :func:`command_vs_velocity`: ``(lo, hi)`` m/s.

    It holds the central ``share`` of the samples ``v`` ``(n, n_dampers)`` and the curve's
    breakpoints (where it has them), padded by 10 %: a few fast samples must not squeeze
    the curve into the middle of the figure.
    """
    x = np.asarray(v, dtype=float).ravel()
    x = x[np.isfinite(x)]
    ends = []
    if x.size:
        ends += list(np.quantile(x, [(1.0 - share) / 2.0, (1.0 + share) / 2.0]))
    knots = getattr(curve, 'velocities', None)
    if knots is not None and len(knots):
        ends += [float(np.min(knots)), float(np.max(knots))]
    if not ends:
        return -0.5, 0.5
    lo, hi = min(ends), max(ends)
    pad = 0.1 * max(hi - lo, 1e-3)
    return lo - pad, hi + pad


def run_names(labels):
    """File-name parts for runs ``[label] -> [name]``, unique and after the runs.

    A bag path's last part (``runs/curve_d`` -> ``curve_d``); where two runs share it
    (``runs/cmin/seed_101``, ``runs/curve/seed_101``) the parts above are added until they
    differ (``cmin_seed_101``). Characters a file name should not hold become ``_``.
    """
    parts = [[re.sub(r'[^A-Za-z0-9_.-]+', '_', p) for p in Path(str(lb)).parts if p != '/']
             or ['run'] for lb in labels]
    depth = 1
    while True:
        names = ['_'.join(p[-depth:]) for p in parts]
        if len(set(names)) == len(names) or depth >= max(len(p) for p in parts):
            break
        depth += 1
    seen: dict[str, int] = {}
    out = []
    for name in names:  # the same label twice: numbered
        seen[name] = seen.get(name, 0) + 1
        out.append(name if seen[name] == 1 else f'{name}_{seen[name]}')
    return out


def histograms(runs, bins=60):
    """Histograms of damper travel (m) and of the command (N s/m), runs overlaid."""
    fig = _pyplot()(figsize=(9, 4))
    ax_t, ax_c = fig.subplots(1, 2)
    for label, s in runs:
        pos = np.asarray(s['position'])
        cmd = np.asarray(s['command'])
        if pos.size:
            ax_t.hist(pos.ravel(), bins=bins, histtype='step', label=label)
        if cmd.size:
            ax_c.hist(cmd.ravel(), bins=bins, histtype='step', label=label)
    ax_t.set_xlabel('travel (m)')
    ax_c.set_xlabel('command (N s/m)')
    ax_t.set_ylabel('samples')
    ax_t.legend(fontsize='small')
    fig.suptitle('Travel and command histograms')
    return fig


def read_history(path):
    """Read an optimize_curve history CSV: ``-> (nfev (k,), best_cost (k,))``."""
    nfev, cost = [], []
    try:
        with open(path, newline='', encoding='utf-8') as fh:
            for row in csv.DictReader(fh):
                nfev.append(float(row['nfev']))
                cost.append(float(row['best_cost']))
    except (KeyError, TypeError, ValueError):
        raise ValueError(f'{path}: not an optimize_curve history (columns nfev, '
                         'best_cost)') from None
    if not nfev:
        raise ValueError(f'{path}: no rows')
    return np.array(nfev), np.array(cost)


def convergence(histories):
    """Best cost against evaluations of optimize_curve runs: ``[(label, path)]``."""
    fig = _pyplot()(figsize=(7, 4.5))
    ax = fig.subplots()
    for label, path in histories:
        nfev, cost = read_history(path)
        ax.plot(nfev, cost, label=label, drawstyle='steps-post')
    ax.set_xlabel('cost evaluations')
    ax.set_ylabel('best cost')
    ax.legend(fontsize='small')
    ax.set_title('PSO convergence')
    return fig


def write_figures(out_dir, figures, dpi=100, overwrite=True):
    """Save ``{name: Figure}`` as ``out_dir/<name>.png``; returns the paths.

    The directory is created. Without ``overwrite`` an existing PNG of the same name is
    refused (FileExistsError) before any file is written. Each file is written under a
    temporary name and renamed, so a failure leaves no half PNG.
    """
    out = Path(out_dir)
    there = [str(out / f'{n}.png') for n in figures if (out / f'{n}.png').exists()]
    if there and not overwrite:
        raise FileExistsError(f'{", ".join(there[:3])}{" ..." if len(there) > 3 else ""}: '
                              'exists (use --overwrite to replace the figures)')
    out.mkdir(parents=True, exist_ok=True)
    paths = []
    for name, fig in figures.items():
        path = out / f'{name}.png'
        tmp = out / f'.{name}.png.tmp'
        try:
            fig.savefig(tmp, format='png', dpi=dpi)
            tmp.chmod(new_file_mode())
            tmp.replace(path)
        finally:
            tmp.unlink(missing_ok=True)
        paths.append(path)
    return paths


def conflict_diagram(lines, passive=None, bound=None, points=(), title='quarter car',
                     comfort='Wk-weighted body acceleration a_w', known_road=None):
    """Draw the conflict diagram: a_w against travel and against tyre-load RMS, two panels.

    ``lines`` ``{name: {'a_w', 'travel', 'tyre' and their '_ci' half-widths: (k,)}}``
    (means over roads, drawn with 95 % error bars); ``passive`` ``(travel, tyre, a_w)``
    (k,) each: the exact passive line (dotted); ``bound`` ``(travel, a_w)``: the bound's
    line against the travel limit; ``points`` ``[(travel, tyre, a_w)]``: the bound at each
    law's own limits (crosses). ``title`` names the model, ``comfort`` the comfort axis.
    ``known_road`` ``{'label': str, 'limit': (travel, a_w), 'active': (travel, a_w) or
    None, 'laws': [(travel, a_w)]}``: the semi-active sequence limit of one known road, its
    non-causal active optimum and the causal laws on that same road, on the travel panel
    (the active optimum as a point where it is inside the axis, else named at its foot).
    """
    fig = _pyplot()(figsize=(15, 5.5))
    ax_t, ax_l = fig.subplots(1, 2, sharey=True)
    # The legend beside the panels, where it hides no point of either.
    fig.subplots_adjust(left=0.06, right=0.72, wspace=0.08)
    for i, (name, d) in enumerate(lines.items()):
        for ax, which in ((ax_t, 'travel'), (ax_l, 'tyre')):
            ax.errorbar(d[which], d['a_w'], xerr=d[which + '_ci'], yerr=d['a_w_ci'],
                        color=f'C{i}', marker='o', markersize=3, linewidth=0.9, capsize=2,
                        label=name)
    if bound is not None:
        ax_t.plot(bound[0], bound[1], color='black', linewidth=1.2,
                  label='causal bound (tyre free)')
    for i, (t, tyre, a) in enumerate(points):
        kw = {'label': "bound at the law's (T, L)"} if i == 0 else {}
        ax_t.plot(t, a, 'kx', **kw)
        ax_l.plot(tyre, a, 'kx')
    if passive is not None:
        ax_t.plot(passive[0], passive[2], color='C0', linestyle=':', linewidth=0.9,
                  label='passive (Lyapunov)')
        ax_l.plot(passive[1], passive[2], color='C0', linestyle=':', linewidth=0.9)
    if known_road is not None:
        _known_road(ax_t, known_road)
    ax_t.set_xlabel('suspension travel RMS (m)')
    ax_l.set_xlabel('dynamic tyre load RMS (N)')
    ax_t.set_ylabel(f'{comfort} (m/s$^2$)')
    fig.legend(*ax_t.get_legend_handles_labels(), fontsize='x-small', loc='center left',
               bbox_to_anchor=(0.73, 0.5))
    fig.suptitle(f'Conflict diagram: {title}, eq. 4 road (95 % intervals over roads)')
    return fig


def _known_road(ax, known):
    # One road's figures beside the means over roads: its own markers, labelled with
    # their values, so they are not read as points of the lines.
    laws = np.asarray(known.get('laws') or np.empty((0, 2)), dtype=float).reshape(-1, 2)
    if laws.size:
        ax.plot(laws[:, 0], laws[:, 1], linestyle='none', marker='.', color='0.45',
                markersize=5, label=f"causal laws on {known['label']}")
    t, a = known['limit']
    ax.plot(t, a, linestyle='none', marker='*', color='crimson', markersize=11,
            label=f"semi-active sequence limit, {known['label']}")
    ax.annotate(f'sequence limit {a:.3f}', (t, a), textcoords='offset points',
                xytext=(6, -10), fontsize='x-small', color='crimson')
    if known.get('active') is None:
        return
    ta, aa = known['active']
    lo, hi = ax.get_ylim()
    if lo <= aa <= hi:
        ax.plot(ta, aa, linestyle='none', marker='*', color='purple', markersize=9,
                label='non-causal active optimum there')
        ax.annotate(f'active optimum {aa:.3f}', (ta, aa), textcoords='offset points',
                    xytext=(6, 4), fontsize='x-small', color='purple')
    else:
        # Far below the laws (a free force nearly floats the body): named, not drawn, so
        # the axis keeps the laws readable.
        ax.plot(ta, lo, linestyle='none', marker='v', color='purple', markersize=7,
                clip_on=False, label=f'non-causal active optimum there: {aa:.3f} at '
                f'{1000 * ta:.1f} mm (below the axis)')


def law_transmissibility(freqs, trans, marks=None):
    """Stepped-sine transmissibilities of laws, with ``marks`` ``{label: f}`` drawn.

    ``trans`` ``{law: (acc (k,), travel (k,))}`` at ``freqs`` (k,) Hz: body acceleration
    ((m/s^2)/m) and travel (m/m) per road height.
    """
    fig = _pyplot()(figsize=(11, 5))
    ax_a, ax_t = fig.subplots(1, 2, sharex=True)
    for name, (acc, tr) in trans.items():
        ax_a.loglog(freqs, acc, label=name, linewidth=0.9)
        ax_t.loglog(freqs, tr, label=name, linewidth=0.9)
    for ax in (ax_a, ax_t):
        mark_frequencies(ax, marks)
        ax.set_xlabel('frequency (Hz)')
    ax_a.set_ylabel('|body acceleration / road| ((m/s$^2$)/m)')
    ax_t.set_ylabel('|travel / road| (m/m)')
    ax_a.legend(fontsize='x-small')
    fig.suptitle('Transmissibility of every law (stepped sines, 4 mm): the invariant points')
    return fig
