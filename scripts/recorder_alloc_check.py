"""Why the runner's recorder allocates with np.zeros: per-sample write cost into fresh buffers.

    .venv/bin/python scripts/recorder_alloc_check.py

Writes 1500 samples of 100 trials x 110 channels (a 3 s, 100-trial batch at 500 Hz) into a
buffer from np.empty, np.zeros and a pre-touched np.ones, and prints microseconds per sample.
On this machine np.empty was ~8x slower than np.zeros (its large allocations are madvised as
huge pages, whose first-touch faults are expensive here).
"""

import time

import numpy as np

K, N, C = 1500, 100, 110


def main() -> None:
    row = np.ones((N, C))
    for name, alloc in (("np.empty", np.empty), ("np.zeros", np.zeros), ("np.ones (pre-touched)", np.ones)):
        buf = alloc((K, N, C))
        t0 = time.perf_counter()
        for k in range(K):
            buf[k] = row
        print(f"{name:22s} {(time.perf_counter() - t0) / K * 1e6:7.1f} us per sample")


if __name__ == "__main__":
    main()
