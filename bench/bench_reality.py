"""Does the curve survive reality? The laws on the ideal and on the vehicle configuration.

Prints, for the quarter car and the truck (class D, 50 km/h, 50 s), on 10 fresh roads
(seeds 101..110; the shipped curves were tuned on seed 1):

1. the table: c_min, c_max, SH, ADD, SH-ADD, the shipped (ideal) curve and the curve
   re-optimized on the vehicle configuration (config/curves/<model>_vehicle_D.yaml,
   written by ``optimize_curve --plant-config config/<model>_vehicle.yaml``), on the ideal
   configuration (the paper's damper) and on the vehicle configuration
   (config/<model>_vehicle.yaml: damper map, 10 ms valve, 2-sample delay, ADC ride
   height, noisy accelerometers). Columns: comfort (ISO 2631 weighted RMS, the cabin's
   VTV for the truck; the objective's figure, transient discarded), jerk peak to peak
   (m/s^3) and travel RMS (m, worst damper), means over the roads; and the comfort change
   against c_min on the same configuration with its paired 95 % interval
   (:func:`damper_control.tools.analysis.paired_change` over the per-road changes);
2. the valve time-constant sweep: each law's comfort on the vehicle configuration at
   valve_time_constant 0, 5, 10, 20 and 40 ms, and its paired change against 0 ms
   (``--figure FILE``: the sweep as a PNG with the paired 95 % intervals as error bars;
   its directory is created, an existing file replaced only with ``--overwrite``).

Every figure comes from the compiled kernels (sim_plant.simulate for the ideal
configuration, sim_plant.hardware for the vehicle one), the same code the optimizer runs.
The load average is printed beside the run time.

    python bench/bench_reality.py
    python bench/bench_reality.py --models quarter_car --seeds 3 --duration 20 --no-sweep
    python bench/bench_reality.py --models truck --laws 'c_min,curve (ideal)' --no-sweep
"""

import argparse
import os
import sys
import time

import numpy as np

from damper_control.core import metrics
from damper_control.core.paths import config_path
from damper_control.optim.objective import DISCARD_S_BY_MODEL, has_rotation
from damper_control.tools.analysis import paired_change
from sim_plant.hardware import simulate_batch_hw
from sim_plant.road import build_road
from sim_plant.scenario import load_scenario_plant, reference_for, Scenario, strategy_law
from sim_plant.simulate import simulate_batch

LAWS = (('c_min', 'passive_min', None), ('c_max', 'passive_max', None),
        ('SH', 'skyhook', None), ('ADD', 'add', None), ('SH-ADD', 'sh_add', None),
        ('curve (ideal)', 'curve', 'ideal'), ('curve (re-opt.)', 'curve', 'real'))
TAUS_MS = (0.0, 5.0, 10.0, 20.0, 40.0)


def figures(scn):
    """Run one scenario in the compiled kernel: ``-> (comfort, jerk p-p, travel RMS)``."""
    plant, scn = load_scenario_plant(scn)
    law, params, _ = strategy_law(scn, plant)
    road = build_road(scn, plant)
    c_ref = reference_for(plant, law, params)
    if plant.hardware.ideal:
        res = simulate_batch(plant, scn.dt, road, law, params[None], c_ref=c_ref)
    else:
        res = simulate_batch_hw(plant, scn.dt, road, law, params[None], seed=scn.seed,
                                c_ref=c_ref)[0]
    fs = 1.0 / scn.dt
    drop = DISCARD_S_BY_MODEL[scn.model]
    n0 = int(round(drop * fs))
    if has_rotation(plant):
        b = res.body_accel[0]
        comfort = metrics.body_vtv(b[:, 0], b[:, 1], b[:, 2], fs, drop)[0]
    else:
        comfort = metrics.weighted_rms(res.sprung_accel[0], fs, 'Wk', drop)
    jerk = metrics.peak_to_peak(metrics.jerk(res.sprung_accel[0, n0:], fs))
    travel = np.max(metrics.rms(res.deflection[0, n0:], axis=0))
    return float(comfort), float(jerk), float(travel)


def change(a, b):
    """Paired change of a against b (%): ``'+1.23 +- 0.45 %'`` (95 % t-interval)."""
    mean, lo, hi, _ = paired_change(a, b)
    return f'{mean:+.2f} +- {(hi - lo) / 2:.2f} %'


def law_figures(model, strategy, seeds, duration, config, curve, overrides=()):
    """Figures ``(n_seeds, 3)`` of one law on one configuration over the roads."""
    return np.array([figures(Scenario(model=model, strategy=strategy, curve=curve,
                                      duration=duration, seed=seed, plant_config=config,
                                      plant_overrides=overrides)) for seed in seeds])


def curves_of(model):
    """Return the ideal and re-optimized curve files of a model (labels of :data:`LAWS`)."""
    return {'ideal': str(config_path('curves', f'{model}_D.yaml')),
            'real': str(config_path('curves', f'{model}_vehicle_D.yaml'))}


def vehicle_config(model, given=None):
    """Return the vehicle configuration of ``model``: ``given`` (a path) or the shipped one."""
    return str(given) if given else str(config_path(f'{model}_vehicle.yaml'))


def table(model, seeds, duration, out, vehicle=None, laws=None):
    """Print the law table of one model (markdown rows); ``vehicle`` a configuration file.

    ``laws``: the row labels to print (default all); c_min, the reference, is run anyway.
    """
    vehicle = vehicle_config(model, vehicle)
    files = curves_of(model)
    out.write(f'\n{model}: class D, 50 km/h, {duration:g} s, roads {seeds[0]}..{seeds[-1]} '
              f'({len(seeds)}); comfort = {"cabin VTV" if model == "truck" else "Wk RMS"} '
              '(m/s^2), change vs c_min on the same configuration (paired 95 %), jerk p-p '
              '(m/s^3), travel RMS (m)\n\n')
    out.write('| law | configuration | comfort | vs c_min (95 %) | jerk p-p | travel |\n')
    out.write('|---|---|---|---|---|---|\n')
    for config, label in ((None, 'ideal'), (vehicle, 'vehicle')):
        ref = None
        for name, strategy, which in LAWS:
            if ref is not None and laws is not None and name not in laws:
                continue
            f = law_figures(model, strategy, seeds, duration, config, files.get(which))
            if ref is None:
                ref = f
                if laws is not None and name not in laws:
                    continue
            rel = '0' if f is ref else change(f[:, 0], ref[:, 0])
            out.write(f'| {name} | {label} | {f[:, 0].mean():.4f} | {rel} | '
                      f'{f[:, 1].mean():.0f} | {f[:, 2].mean():.4f} |\n')
            out.flush()


def sweep(model, seeds, duration, out, vehicle=None, laws=None):
    """Print the valve sweep of one model (``vehicle``: a configuration file, else shipped).

    ``laws``: the row labels to run (default all).

    Returns ``{law: (change (len(TAUS_MS),), half-width (len(TAUS_MS),))}``: the paired
    comfort change against 0 ms (%) and its 95 % half-width, 0 at 0 ms.
    """
    vehicle = vehicle_config(model, vehicle)
    files = curves_of(model)
    out.write(f'\n{model}: valve time constant on the vehicle configuration: comfort '
              '(m/s^2) at 0 ms, then the paired change vs 0 ms (95 %); jerk p-p (m/s^3) in '
              'brackets\n\n')
    out.write('| law | ' + ' | '.join(f'{t:g} ms' for t in TAUS_MS) + ' |\n')
    out.write('|---' * (len(TAUS_MS) + 1) + '|\n')
    means = {}
    for name, strategy, which in LAWS:
        if laws is not None and name not in laws:
            continue
        cells, base, row, half = [], None, [], []
        for tau in TAUS_MS:
            f = law_figures(model, strategy, seeds, duration, vehicle, files.get(which),
                            (('damper.valve_time_constant', tau * 1e-3),))
            if base is None:
                base = f
                row.append(0.0)
                half.append(0.0)
                cells.append(f'{f[:, 0].mean():.4f} ({f[:, 1].mean():.0f})')
            else:
                mean, lo, hi, _ = paired_change(f[:, 0], base[:, 0])
                row.append(mean)
                half.append((hi - lo) / 2)
                cells.append(f'{change(f[:, 0], base[:, 0])} ({f[:, 1].mean():.0f})')
        means[name] = (np.array(row), np.array(half))
        out.write(f'| {name} | ' + ' | '.join(cells) + ' |\n')
        out.flush()
    return means


def sweep_figure(sweeps, path):
    """Write the sweeps of :func:`sweep` ``{model: {law: (change, half)}}`` as one PNG.

    A panel per model; each law's paired change against 0 ms with its 95 % interval.
    """
    from damper_control.tools import plots
    figure = plots.figure_class()(figsize=(5.0 * len(sweeps), 4.0))
    for j, (model, means) in enumerate(sweeps.items()):
        ax = figure.add_subplot(1, len(sweeps), j + 1)
        for k, (name, (row, half)) in enumerate(means.items()):
            # a small shift per law keeps overlapping error bars apart
            taus = np.asarray(TAUS_MS) + 0.4 * (k - (len(means) - 1) / 2)
            ax.errorbar(taus, row, yerr=half, marker='o', markersize=3, capsize=2,
                        label=name)
        ax.set_xlabel('valve time constant (ms)')
        ax.set_ylabel('comfort change vs 0 ms (%, paired 95 % interval)')
        ax.set_title(f'{model}, vehicle configuration')
        ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8)
    figure.tight_layout()
    directory, name = os.path.split(os.path.abspath(path))
    return plots.write_figures(directory, {os.path.splitext(name)[0]: figure})[0]


def main(argv=None):
    """Run the table (and the sweep) for each model; returns 0."""
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument('--models', default='quarter_car,truck')
    p.add_argument('--seeds', type=int, default=10, help='fresh roads 101..100+N')
    p.add_argument('--duration', type=float, default=50.0)
    p.add_argument('--no-sweep', action='store_true')
    p.add_argument('--laws', help='the rows to run, comma-separated labels (default all: '
                   + ','.join(name for name, _, _ in LAWS) + '); a short form of the tables '
                   'with the same rows, bit for bit, as the full run')
    p.add_argument('--no-table', action='store_true', help='the valve sweep only')
    p.add_argument('--figure', help='PNG of the valve sweep (e.g. runs/figures/valve_sweep.png)')
    p.add_argument('--overwrite', action='store_true', help='replace an existing --figure')
    p.add_argument('--plant-config', metavar='FILE', help='the vehicle configuration in place '
                   'of config/<model>_vehicle.yaml (one model: e.g. identify_damper --plant-out)')
    args = p.parse_args(argv)
    if args.plant_config:
        from sim_plant.scenario import plant_config_model
        try:
            made = plant_config_model(args.plant_config)
        except (OSError, ValueError) as exc:
            p.error(f'--plant-config {args.plant_config}: {exc}')
        if args.models != made:
            if args.models != p.get_default('models'):
                p.error(f'--plant-config {args.plant_config} is a {made}; --models {args.models}')
            args.models = made
    if args.figure and os.path.exists(args.figure) and not args.overwrite:
        p.error(f'--figure {args.figure}: exists (use --overwrite to replace it)')
    laws = None
    if args.laws:
        laws = tuple(x.strip() for x in args.laws.split(','))
        unknown = sorted(set(laws) - {name for name, _, _ in LAWS})
        if unknown:
            p.error(f'--laws: unknown {unknown} (expected of '
                    f'{[name for name, _, _ in LAWS]})')
    seeds = tuple(range(101, 101 + args.seeds))
    t0 = time.perf_counter()
    sweeps = {}
    for model in args.models.split(','):
        if not args.no_table:
            table(model, seeds, args.duration, sys.stdout, args.plant_config, laws)
        if not args.no_sweep:
            sweeps[model] = sweep(model, seeds, args.duration, sys.stdout, args.plant_config,
                                  laws)
    if args.figure and sweeps:
        print(f'\nfigure: {sweep_figure(sweeps, args.figure)}')
    print(f'\n({time.perf_counter() - t0:.0f} s, load average '
          f'{"/".join(f"{x:.2f}" for x in os.getloadavg())}, {os.cpu_count()} cores)')
    return 0


if __name__ == '__main__':
    sys.exit(main())
