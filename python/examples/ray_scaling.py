"""Wall time of the audit's Monte Carlo study on a local Ray with W workers, each task
at one thread (RAYON_NUM_THREADS=1), for docs/performance.md.

    python python/examples/ray_scaling.py DRAWS WORKERS

flies 2·WORKERS shards of a DRAWS-draw study of the full configuration after warming
the workers up (process start, module import), and prints the time from submitting
the shards to having their bytes, and the merge's time (the nominal audit, reading the
shards, aggregating). Needs `pip install './python[ray]'`.
"""

import os
import sys
import time

import ray

from quadspec import distributed

draws, workers = int(sys.argv[1]), int(sys.argv[2])
ray.init(num_cpus=workers, include_dashboard=False, log_to_driver=False)
task = ray.remote(distributed._fly).options(
    num_cpus=1, runtime_env={"env_vars": {"RAYON_NUM_THREADS": "1"}}
)
ray.get([task.remote(1, 1, 1, 1, True, None) for _ in range(workers)])
shards = 2 * workers
t0 = time.perf_counter()
parts = ray.get([task.remote(k, shards, draws, None, False, None) for k in range(1, shards + 1)])
t1 = time.perf_counter()
report = distributed.merge(parts)
t2 = time.perf_counter()
print(
    f"workers={workers} draws={draws} shards={shards} flight={t1 - t0:.2f}s "
    f"merge={t2 - t1:.2f}s runs={report['uncertainty']['runs']} load={os.getloadavg()}"
)
ray.shutdown()
