"""Figures of an identification: points and fitted map per current, residuals, loops.

The identification (:mod:`damper_control.ident`) is read through its fields only.

matplotlib is imported late (:mod:`damper_control.tools.plots`), PlotsUnavailable
without it. Files are PNG, written whole (a temporary name, then renamed).
"""

import os

import numpy as np

from damper_control.tools.plots import figure_class


def identification_figure(ident):
    """Return a figure: points and map per current, residuals, the fastest loop."""
    fig = figure_class()(figsize=(12, 11))
    ax_m, ax_r, ax_l, ax_z, ax_s, ax_c = fig.subplots(3, 2).ravel()
    pts = ident.points
    lo = ident.velocity_range['compression'][0]
    hi = ident.velocity_range['rebound'][1]
    v = np.linspace(1.1 * lo, 1.1 * hi, 600)
    for cur in [0.0] + list(ident.currents):
        sel = np.abs(pts.current - cur) <= 5e-3
        label = 'de-energized (0 A)' if cur == 0 else f'{cur:g} A'
        line, = ax_m.plot(v, ident.force(v, cur), linewidth=1, label=label,
                          linestyle='--' if cur == 0 else '-')
        ax_m.plot(pts.v[sel], pts.force[sel], 'o', markersize=3, color=line.get_color())
        sp = ident.strokes
        ss = np.abs(sp.current - cur) <= 5e-3
        res = ident.force(sp.v[ss], cur) - sp.force[ss]
        ax_r.plot(sp.v[ss], 100 * res / np.maximum(np.abs(sp.force[ss]), 1e-9), '.',
                  markersize=2, color=line.get_color())
        zoom = np.abs(v) <= 0.15
        ax_z.plot(v[zoom], ident.force(v[zoom], cur), linewidth=1, color=line.get_color(),
                  linestyle='--' if cur == 0 else '-')
        zs = sel & (np.abs(pts.v) <= 0.15)
        ax_z.plot(pts.v[zs], pts.force[zs], 'o', markersize=3, color=line.get_color())
    for ax in (ax_m, ax_z):
        ax.axvspan(lo, hi, color='0.93', zorder=0)
        ax.set_xlabel('velocity (m/s, rebound > 0)')
        ax.set_ylabel('force (N)')
    ax_m.set_title('peak-velocity points and the fitted map (grey: tested range)')
    ax_m.legend(fontsize='x-small', loc='upper left')
    ax_z.set_xlim(-0.16, 0.16)
    ax_z.set_title('the same below 0.15 m/s (knee, bleed)')
    ax_r.set_title('residuals of every stroke: map - stroke (% of its force)')
    ax_r.set_xlabel('velocity (m/s)')
    ax_r.set_ylabel('%')
    ax_r.axhline(0, color='k', linewidth=0.5)
    h = ident.hysteresis
    if h and h['file'] in ident.loops:
        t, x, vv, f_corr, cur, st, labels = ident.loops[h['file']]
        k = int(np.argmax(np.abs(st.v)))
        members = np.flatnonzero(labels == labels[k])
        a, b = st.start[members[0]], st.stop[members[-1]]
        ax_l.plot(vv[a:b], f_corr[a:b], linewidth=0.6, label='measured loop (gas, friction off)')
        ax_l.plot(vv[a:b], ident.force(vv[a:b], st.current[k]), linewidth=1,
                  label='identified map')
        ax_l.set_title(f'loop at {h["at_velocity"]:.3g} m/s, {h["at_current"]:g} A: width '
                       f'{h["width_N"]:.0f} N at v = 0, lag {1e3 * h["lag_s"]:.2f} ms')
        ax_l.set_xlabel('velocity (m/s)')
        ax_l.set_ylabel('force (N)')
        ax_l.legend(fontsize='x-small')
    _steps(ax_s, ident)
    _coil(ax_c, ident)
    fig.tight_layout()
    return fig


def _steps(ax, ident):
    """Draw the step responses (force normalized 0 -> 1) with the fitted model."""
    for st in ident.steps:
        t, f, model = st.window
        pre = t < 0
        f0, f1 = np.mean(model[pre]), np.mean(model[-20:])
        line, = ax.plot(1e3 * t, (f - f0) / (f1 - f0), linewidth=0.5, alpha=0.6)
        ax.plot(1e3 * t, (model - f0) / (f1 - f0), linewidth=1.2, color=line.get_color(),
                label=f'{"up" if st.direction > 0 else "down"} at {st.velocity:+.2f} m/s: '
                f'{1e3 * st.time_constant:.1f} ms, delay {1e3 * st.delay:.1f} ms')
    v = ident.valve
    if v:
        ax.set_title(f'current steps: force (thin) and fitted model; plant: '
                     f'{1e3 * v["time_constant_s"]:.2f} ms, delay {v["delay_ms"]:.2f} ms')
    ax.set_xlabel('time from the command step (ms)')
    ax.set_ylabel('normalized force')
    ax.set_xlim(-20, 80)
    ax.legend(fontsize='xx-small')


def _coil(ax, ident):
    """Draw the valve per step: time constant and delay against velocity."""
    for sgn, marker in ((1, '^'), (-1, 'v')):
        sel = [s for s in ident.steps if s.direction == sgn]
        if sel:
            ax.plot([s.velocity for s in sel], [1e3 * s.time_constant for s in sel], marker,
                    label=f'time constant, steps {"up" if sgn > 0 else "down"}')
            ax.plot([s.velocity for s in sel], [1e3 * s.delay for s in sel], marker,
                    mfc='none', label=f'delay, steps {"up" if sgn > 0 else "down"}')
    ax.set_xlabel('stroke velocity (m/s)')
    ax.set_ylabel('ms')
    ax.set_title('valve per step: up and down, by velocity')
    if ident.steps:
        ax.legend(fontsize='xx-small')


def write_figures(ident, directory):
    """Write the figures as PNG into directory; ``-> [paths]``."""
    os.makedirs(directory, exist_ok=True)
    path = os.path.join(directory, f'{ident.name}_identification.png')
    tmp = os.path.join(directory, f'.tmp-{ident.name}_identification.png')
    try:
        identification_figure(ident).savefig(tmp, dpi=90)
        os.replace(tmp, path)
    finally:
        if os.path.exists(tmp):
            os.unlink(tmp)
    return [path]
