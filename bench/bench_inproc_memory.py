"""Bench: time and peak memory of long inproc runs, single pass against parts streamed.

``run_scenario --transport inproc`` (truck by default, its class D curve) for each duration,
each in a fresh process; peak resident memory is that process's ru_maxrss. The single
pass (the whole series in memory, then the bag: run_inproc's path) runs beside it
for the durations given by ``--single`` (default 1 and 10 minutes), and reads the bag
back for the metrics (streamed, run_scenario scores the parts as they are written); the two
bags are compared byte for byte, and the two metrics dicts.

    python bench/bench_inproc_memory.py [--model truck] [--road iso] [--minutes 1,10,60]
        [--single 1,10]
"""

import argparse
import filecmp
import json
import os
import subprocess
import sys
import tempfile

CHILD = '''
import json, resource, sys, time
from damper_control.cli import run_scenario
from sim_plant.scenario import Scenario
mode, model, seconds, out, road = (sys.argv[1], sys.argv[2], float(sys.argv[3]), sys.argv[4],
                                   sys.argv[5])
scn = Scenario(model=model, duration=seconds, road=road,
               **({'strategy': 'skyhook'} if road == 'sweep' else {}))
t0 = time.perf_counter()
if mode == 'stream':
    metrics, _ = run_scenario.run(scn, out)
else:
    from damper_control.bag import read_series
    from damper_control.tools.run_bag import write_run_bag
    from damper_control.tools import analysis
    from damper_control.tools.inproc import run_inproc
    run = run_inproc(scn)
    write_run_bag(out, run)
    metrics = analysis.series_metrics(read_series(out), c_limits=(run.plant.c_min,
                                                                 run.plant.c_max))
wall = time.perf_counter() - t0
rss = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0
print(json.dumps({'wall': wall, 'rss_mb': rss, 'weighted_rms': metrics['weighted_rms'],
                  'metrics': metrics}))
'''


def child(mode, model, seconds, out, road):
    res = subprocess.run([sys.executable, '-c', CHILD, mode, model, str(seconds), out, road],
                         check=True, capture_output=True, text=True)
    return json.loads(res.stdout.strip().splitlines()[-1])


def load():
    return '/'.join(f'{x:.2f}' for x in os.getloadavg())


def same_bag(a, b):
    names = sorted(os.listdir(a))
    if names != sorted(os.listdir(b)):
        return False
    # Compared in small reads: a forked child inherits this process's peak RSS (Linux
    # ru_maxrss), so reading two 10-minute bags whole here would show in the next run.
    return all(filecmp.cmp(os.path.join(a, n), os.path.join(b, n), shallow=False)
               for n in names)


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument('--model', default='truck')
    p.add_argument('--road', default='iso', choices=['iso', 'sweep'],
                   help='iso (the curve) or sweep (skyhook, the default sweep)')
    p.add_argument('--minutes', default='1,10,60', help='comma-separated durations (min)')
    p.add_argument('--single', default='1,10', help='durations also run in one pass')
    args = p.parse_args(argv)
    minutes = [float(m) for m in args.minutes.split(',') if m]
    single = {float(m) for m in args.single.split(',') if m}
    print(f'== inproc {args.model}, {args.road} road: peak RSS and wall time (cpus '
          f'{os.cpu_count()}, load {load()}) ==')
    print(f'{"minutes":>8} {"mode":>7} {"wall s":>8} {"peak RSS MB":>12} {"weighted_rms":>13} '
          f'{"same bag":>9} {"same metrics":>13}')
    for m in minutes:
        with tempfile.TemporaryDirectory() as tmp:
            rows = {}
            for mode in ('stream', 'single') if m in single else ('stream',):
                out = os.path.join(tmp, mode, 'bag')
                os.makedirs(os.path.dirname(out))
                rows[mode] = child(mode, args.model, 60.0 * m, out, args.road)
            bags = [os.path.join(tmp, mode, 'bag') for mode in ('stream', 'single')]
            same = same_bag(*bags) if 'single' in rows else ''
            same_m = rows['stream']['metrics'] == rows['single']['metrics'] if same else ''

            for mode, r in rows.items():
                print(f'{m:>8g} {mode:>7} {r["wall"]:>8.1f} {r["rss_mb"]:>12.0f} '
                      f'{r["weighted_rms"]:>13.6f} {str(same):>9} {str(same_m):>13}  load '
                      f'{load()}')
            sys.stdout.flush()
    return 0


if __name__ == '__main__':
    sys.exit(main())
