"""Time the metrics on a PSO-sized batch: 30 particles x 50 s at 1 kHz (a few seconds)."""

import time

import numpy as np

from damper_control.core import metrics


def main():
    """Print wall time per call for the batch metrics."""
    fs = 1000.0
    rng = np.random.default_rng(0)
    a = rng.standard_normal((30, int(50 * fs)))
    c = 1750.0 + 1250.0 * np.sign(rng.standard_normal(a.shape))
    calls = {
        'weighted_rms': lambda: metrics.weighted_rms(a, fs, discard_s=2.0),
        'vdv': lambda: metrics.vdv(a, fs, discard_s=2.0),
        'jerk p-p': lambda: metrics.peak_to_peak(metrics.jerk(a, fs)),
        'switching_rate': lambda: metrics.switching_rate(c, fs, 500.0, 3000.0),
        'total_variation_rate': lambda: metrics.total_variation_rate(c, fs),
        'welch_psd': lambda: metrics.welch_psd(a, fs),
        'summarize (1-D)': lambda: metrics.summarize(a[0], fs, discard_s=2.0),
    }
    print(f'batch {a.shape} at fs = {fs:g} Hz')
    for name, call in calls.items():
        call()
        t0 = time.perf_counter()
        for _ in range(3):
            call()
        print(f'{name:22s} {(time.perf_counter() - t0) / 3 * 1e3:8.1f} ms')


if __name__ == '__main__':
    main()
