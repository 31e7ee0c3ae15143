"""Write (or check) config/road_response/<model>.yaml from the model: the estimator's plant data.

The road estimate of a controller needs the plant's response to the road per unit Gq
(:func:`damper_control.core.road_estimate.response_table`); the controller reads it from
config/ (:func:`damper_control.core.road_schedule.load_response_table`) so that it never
loads the simulator. This computes it from ``sim_plant`` and writes it (atomically).

Usage: ``python -m damper_control.tools.road_response [--model quarter_car] [--check]``
(``--check``: compare the shipped file with the model, exit 1 on a difference beyond
``road_schedule.SAME_RTOL``). A vehicle whose payload is known gets its own table:
``--model quarter_car --set quarter_car.sprung_mass=480 --out FILE`` (the controller's
``road_response_file``); a payload mass outside :data:`PAYLOAD_RANGE` times the model's
is refused in one line (the truck's payload sits on the chassis: ``truck.m_f``).
"""

import argparse
import sys

from damper_control.core import road_estimate, road_schedule
from sim_plant.models import load_plant, model_config_path, MODELS, read_plant_params
from sim_plant.scenario import parse_overrides, ScenarioError

# The masses a payload changes, and how far from the model's they may be (a ratio).
PAYLOAD_MASSES = {'quarter_car.sprung_mass', 'truck.m_f'}
PAYLOAD_RANGE = (0.5, 2.0)


def check_payload(model, overrides):
    """Refuse a payload mass outside PAYLOAD_RANGE of the model's; ValueError, one line."""
    params = read_plant_params(str(model_config_path(model)))
    for key, value in overrides:
        if key in PAYLOAD_MASSES:
            section, _, name = key.partition('.')
            nominal = float(params[section][name])
            lo, hi = PAYLOAD_RANGE
            if not lo * nominal <= value <= hi * nominal:
                raise ValueError(f'{key}: {value:g} kg is {value / nominal:.2f} x {model} '
                                 f'({nominal:g} kg), outside the plausible {lo:g}-{hi:g} x')


def model_table(model, overrides=()):
    """Return the response table of ``model`` (config/<model>.yaml, with overrides)."""
    check_payload(model, overrides)
    plant, _ = load_plant(model, overrides=dict(overrides))
    # With the block scatter for the controller's block length (its block_clip needs it).
    return road_estimate.response_table(plant, block_s=road_schedule.schedule_params().block_s)


def up_to_date(model):
    """Return True if the shipped table agrees with the model's (``SAME_RTOL``)."""
    return road_schedule.same_table(road_schedule.load_response_table(model),
                                    model_table(model))


def main(argv=None):
    """Write or check the response tables; returns the exit code."""
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument('--model', action='append', choices=list(MODELS),
                   help='model (repeatable; default all)')
    p.add_argument('--check', action='store_true', help='compare, do not write')
    p.add_argument('--set', action='append', default=[], metavar='SECTION.NAME=VALUE',
                   help='a plant parameter for this vehicle, e.g. quarter_car.sprung_mass=480 '
                   '(with --out and one --model)')
    p.add_argument('--out', help='file to write (default: the shipped config/road_response/'
                   '<model>.yaml)')
    args = p.parse_args(argv)
    if args.set or args.out:
        if args.check or not args.out or len(args.model or ()) != 1:
            p.error('--set and --out need each other and one --model, without --check')
        try:
            overrides = parse_overrides(args.set)
            table = model_table(args.model[0], overrides)
        except (ScenarioError, ValueError) as exc:
            print(f'road_response: {exc}', file=sys.stderr)
            return 2
        road_schedule.write_response_table(args.out, args.model[0], table, overrides)
        print(f'wrote {args.out}')
        return 0
    bad = 0
    for model in args.model or MODELS:
        if args.check:
            ok = up_to_date(model)
            print(f'{model}: ' + ('up to date' if ok else 'differs from the model'))
            bad += not ok
        else:
            path = road_schedule.response_file(model)
            path.parent.mkdir(parents=True, exist_ok=True)
            road_schedule.write_response_table(path, model, model_table(model))
            print(f'wrote {path}')
    return 1 if bad else 0


if __name__ == '__main__':
    sys.exit(main())
