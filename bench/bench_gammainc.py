"""Why the road estimate keeps its own incomplete gamma function: scipy.special's cost.

The robust window divides by ``road_estimate.clipped_mean_ratio`` at every block end in the
controller node, which imports no scipy. This prints, each in a fresh interpreter, the
import time and the resident-memory growth of ``scipy.special`` on top of what the node
imports anyway, then the time per call of the ratio through ``road_estimate.gammainc`` /
``gamma_median`` and through ``scipy.special.gammainc`` / ``gammaincinv``, and their
largest difference on a grid of cv2.

    python bench/bench_gammainc.py
"""

import json
import subprocess
import sys
import timeit

import numpy as np

_IMPORT = '''
import json, resource, sys, time
import damper_control.ros.controller_node
before = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
t0 = time.perf_counter()
from scipy import special
dt = time.perf_counter() - t0
grew = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss - before
print(json.dumps({'s': dt, 'kib': grew, 'had': 'scipy.special' in sys.modules}))
'''


def _scipy_ratio(special, cv2, clip):
    k = 1.0 / cv2
    t = clip * float(special.gammaincinv(k, 0.5)) / k
    return float(special.gammainc(k + 1.0, k * t) + t * (1.0 - special.gammainc(k, k * t)))


def main():
    """Print the figures; returns 0."""
    from scipy import special

    from damper_control.core import road_estimate as re
    runs = [json.loads(subprocess.run([sys.executable, '-c', _IMPORT], capture_output=True,
                                      text=True, check=True).stdout) for _ in range(3)]
    print("import scipy.special after the node's imports (3 fresh interpreters): "
          + ', '.join(f'{r["s"] * 1e3:.0f} ms +{r["kib"] / 1024:.1f} MiB' for r in runs))
    n = 2000
    own = timeit.timeit(lambda: re.clipped_mean_ratio(0.5, 2.0), number=n) / n
    lib = timeit.timeit(lambda: _scipy_ratio(special, 0.5, 2.0), number=n) / n
    grid = np.linspace(0.15, 2.0, 60)
    diff = max(abs(re.clipped_mean_ratio(c, 2.0) - _scipy_ratio(special, c, 2.0)) for c in grid)
    print(f'clipped_mean_ratio per call: own {own * 1e6:.1f} us, scipy.special '
          f'{lib * 1e6:.1f} us; largest difference over cv2 0.15-2: {diff:.1e}')
    return 0


if __name__ == '__main__':
    sys.exit(main())
