"""The whole loop: a damper tested on the virtual dyno, identified, and driven on the car.

For each model the virtual dyno (sim_plant.dyno: 10 ms valve, 2 ms delay, 2 % force noise,
gas force, 20 N friction, 1 ms hysteresis lag, temperature drift) tests the shipped map of
the vehicle configuration (config/<model>_vehicle.yaml); identify_damper's library
identifies the map and the valve; then the shipped curve (config/curves/<model>_D.yaml)
runs on the vehicle configuration with the true damper and with the identified one (map,
valve time constant, delay), on the same fresh roads. Prints the map error, the valve
figures and the comfort on both with the paired change (95 % interval over the roads,
:func:`damper_control.tools.analysis.paired_change`). The load average is printed beside.
``--kind softening``: the true damper is the map mirrored in current (a softening valve,
``current_effect: softening``; the vehicle configuration with that map and its valve), and
the identified map is written as a softening one. With the quarter car (``--kind map``) it
also prints the test plan's figures of docs/damper.md: the share of a run's samples beyond
the tested velocities, and what the plant's single lag makes of a valve behind a coil.

    python bench/bench_identify.py
    python bench/bench_identify.py --models quarter_car --seeds 3 --duration 20
    python bench/bench_identify.py --kind softening
"""

import argparse
import os
import sys
import tempfile
import time

import numpy as np
import yaml

from damper_control.core import damper_map
from damper_control.core.damper_map import load_map, map_to_dict
from damper_control.core.fileio import atomic_write_text
from damper_control.core.paths import config_path
from damper_control.ident import damper_file
from damper_control.ident.dynofile import data_from_record
from damper_control.ident.identify import identify, Options
from damper_control.tools.analysis import paired_change
from damper_control.tools.inproc import run_inproc
from sim_plant import dyno
from sim_plant.models import read_plant_params
from sim_plant.scenario import Scenario

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from bench_reality import law_figures  # noqa: E402, I100 (a bench script beside this one)


def map_error(ident, truth):
    """Worst RMS error (% of RMS true force) over the rows, tested range, both sides."""
    worst = 0.0
    for cur in [0.0] + list(ident.currents):
        e, f = [], []
        for a, b in ident.velocity_range.values():
            v = np.linspace(a, b, 400)
            true = truth.force(v, np.full(v.size, cur))
            e.append(ident.force(v, cur) - true)
            f.append(true)
        e, f = np.concatenate(e), np.concatenate(f)
        worst = max(worst, 100 * float(np.sqrt(np.mean(e ** 2) / np.mean(f ** 2))))
    return worst


def true_vehicle(vehicle, mp, workdir):
    """Write mp and the vehicle configuration with it as its map: ``-> config path``."""
    path = os.path.join(workdir, f'{mp.name}.yaml')
    atomic_write_text(path, yaml.safe_dump({'damper_map': map_to_dict(mp)}))
    with open(vehicle, encoding='utf-8') as fh:
        doc = yaml.safe_load(fh)
    doc['plant_node']['ros__parameters']['damper']['map'] = path
    cfg = os.path.join(workdir, f'{mp.name}_vehicle.yaml')
    atomic_write_text(cfg, yaml.safe_dump(doc))
    return cfg


def run_model(model, seeds, duration, out, workdir, kind='map'):
    """Identify the model's damper on the dyno, then compare comfort; prints a block."""
    vehicle = str(config_path(f'{model}_vehicle.yaml'))
    hw = read_plant_params(vehicle)['damper']
    mp = load_map(config_path(hw['map']))
    char = dyno.Characteristic(mp, kind)
    damper = dyno.DynoDamper(char, time_constant=hw['valve_time_constant'],
                             delay=hw['command_delay'] * 0.001)
    truth = vehicle if kind == 'map' else true_vehicle(vehicle, char.as_map(), workdir)
    recs = dyno.run_campaign(damper, dyno.Protocol(), np.random.default_rng(7))
    ident = identify([data_from_record(recs['characteristic'])],
                     data_from_record(recs['gas']), [data_from_record(recs['steps'])],
                     Options(name=f'{model}_identified'))
    path = os.path.join(workdir, f'{model}_identified.yaml')
    damper_file.write_map(ident, [], path)
    # The identified damper as identify_damper --plant-out writes it: map and valve on
    # the vehicle configuration (its sensors stay).
    plant = os.path.join(workdir, f'{model}_identified_vehicle.yaml')
    atomic_write_text(plant, damper_file.plant_text(ident, path, vehicle))
    curve = str(config_path('curves', f'{model}_D.yaml'))
    err = map_error(ident, damper.characteristic)
    out.write(f'\n{model} ({ident.current_effect}): map error {err:.2f} % RMS '
              f'(worst row), valve {1e3 * ident.valve["time_constant_s"]:.2f} ms '
              f'(true {1e3 * damper.time_constant:g}), delay {ident.valve["delay_ms"]:.2f} ms '
              f'-> {ident.valve["command_delay_samples"]} samples (true '
              f'{1e3 * damper.delay:g} ms)\n')
    true = law_figures(model, 'curve', seeds, duration, truth, curve)
    idf = law_figures(model, 'curve', seeds, duration, plant, curve)
    mean, lo, hi, _ = paired_change(idf[:, 0], true[:, 0])
    out.write(f'shipped curve, class D, 50 km/h, {duration:g} s, roads {seeds[0]}..'
              f'{seeds[-1]}: comfort true damper {true[:, 0].mean():.4f}, identified '
              f'{idf[:, 0].mean():.4f}, change {mean:+.3f} % [{lo:+.3f}, {hi:+.3f}] (95 %)\n')
    if model == 'quarter_car' and kind == 'map':
        plan_figures(model, plant, path, curve, hw, out)
    out.flush()
    return mean, lo, hi


def plan_figures(model, plant, ident_map, curve, hw, out):
    """Print the test plan's figures (docs/damper.md, "How to test a damper").

    The share of a seed-1 run's samples (the curve, class D, 50 km/h, 50 s, on the
    identified damper) beyond 1.3 m/s and beyond the identified map's tested range; and a
    60 Hz coil (damping 0.5) before the valve: the plant's single lag and delay it fits.
    """
    run = run_inproc(Scenario(model=model, strategy='curve', curve=curve, plant_config=plant,
                              seed=1))
    v = run.result.v_d
    tested = damper_map.measured_range(ident_map)
    out.write(f'test plan, seed 1, class D, 50 km/h, 50 s: '
              f'{100 * damper_map.share_beyond(v, (-1.3, 1.3)):.1f} % of the samples beyond '
              f'1.3 m/s, {100 * damper_map.share_beyond(v, tested):.1f} % beyond the tested '
              f'{tested[1]:.2f} m/s\n')
    char = dyno.Characteristic(load_map(config_path(hw['map'])))
    coil = dyno.DynoDamper(char, coil_frequency=60.0, coil_damping=0.5)
    recs = dyno.run_campaign(coil, dyno.Protocol(), np.random.default_rng(1))
    valve = identify([data_from_record(recs['characteristic'])],
                     data_from_record(recs['gas']), [data_from_record(recs['steps'])],
                     Options()).valve
    out.write(f'test plan, a 60 Hz coil (damping 0.5) before a {1e3 * coil.time_constant:g} ms '
              f'valve: the plant lag {1e3 * valve["time_constant_s"]:.2f} ms, delay '
              f'{valve["delay_ms"]:.2f} ms, the coil\'s own delay {valve["coil"]["delay_ms"]:.2f}'
              f' ms\n')


def main(argv=None):
    """Run the bench; prints the figures."""
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument('--models', default='quarter_car,truck')
    p.add_argument('--seeds', type=int, default=5, help='fresh roads 201..200+N')
    p.add_argument('--duration', type=float, default=30.0)
    p.add_argument('--kind', choices=['map', 'softening'], default='map',
                   help='the true damper: the shipped map, or it mirrored (softening)')
    args = p.parse_args(argv)
    seeds = list(range(201, 201 + args.seeds))
    t0 = time.time()
    with tempfile.TemporaryDirectory() as work:
        for model in args.models.split(','):
            run_model(model, seeds, args.duration, sys.stdout, work, args.kind)
    print(f'\n{time.time() - t0:.0f} s, load average {os.getloadavg()[0]:.1f} '
          f'({os.cpu_count()} cores)')


if __name__ == '__main__':
    main()
