"""Write (or check) config/road_response/<model>.yaml from the model: the estimator's plant data.

The road estimate of a controller needs the plant's response to the road per unit Gq
(:func:`damper_control.core.road_estimate.response_table`); the controller reads it from
config/ (:func:`damper_control.core.road_schedule.load_response_table`) so that it never
loads the simulator. This computes it from ``sim_plant`` and writes it (atomically).

Usage: ``python -m damper_control.tools.road_response [--model quarter_car] [--check]``
(``--check``: compare the shipped file with the model, exit 1 on a difference beyond
``road_schedule.SAME_RTOL``).
"""

import argparse
import sys

from damper_control.core import road_estimate, road_schedule
from sim_plant.models import load_plant, MODELS


def model_table(model):
    """Return the response table of ``model`` computed from config/<model>.yaml."""
    plant, _ = load_plant(model)
    return road_estimate.response_table(plant)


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
    args = p.parse_args(argv)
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
