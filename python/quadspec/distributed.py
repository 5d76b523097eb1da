"""The audit's Monte Carlo study spread over processes or machines with Ray.

The study splits by draw index: shard K of M flies the draws k with k mod M = K - 1,
and draw k's numbers depend only on the seed and k. :func:`run_study` submits one Ray
task per shard; each task calls the Rust shard runner (:func:`run_shard`, the GIL
released) and returns the shard file's bytes, and the driver merges them with the Rust
merge (:func:`merge`), which checks that they make one study and returns the report
``quadspec audit`` writes for the same seed and draws, byte for byte.

Ray is an optional extra (``pip install ./python[ray]``) and is imported here only, in
:func:`run_study`; :func:`run_shard` and :func:`merge` need no Ray (a Slurm job array
can call them, or the CLI's ``quadspec audit --shard K/M`` and ``quadspec merge``).
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any, Dict, List, Optional, Sequence

from . import _quadspec

__all__ = ["merge", "run_shard", "run_study"]


def run_shard(
    shard: int,
    shards: int,
    *,
    draws: int,
    seed: Optional[int] = None,
    quick: bool = False,
    config_text: Optional[str] = None,
) -> bytes:
    """Shard ``shard`` (from 1) of ``shards`` of the study of ``draws`` draws from
    ``seed`` (``quadspec audit --shard K/M``): the shard file's bytes. ``quick`` is the
    audit's ``--quick``; ``config_text`` the text of a TOML file whose
    ``[uncertainty]`` table sets the distributions."""
    return _quadspec.audit_shard(
        shard, shards, quick=quick, draws=draws, seed=seed, config_text=config_text
    )


def merge(
    shards: Sequence[bytes],
    out: Optional[str] = None,
    names: Optional[Sequence[str]] = None,
) -> Dict[str, Any]:
    """Merges shard files' bytes (``quadspec merge``): raises ``ValueError`` naming the
    missing, doubled or foreign shard (``names``, default ``shards[i]``) before anything
    is flown or written; otherwise flies the nominal audit, writes the report under
    ``out`` when given and returns audit.json as a dict."""
    return json.loads(_quadspec.audit_merge(list(shards), out, list(names) if names else None))


def _fly(
    shard: int, shards: int, draws: int, seed: Optional[int], quick: bool, config_text: Optional[str]
) -> bytes:
    return run_shard(shard, shards, draws=draws, seed=seed, quick=quick, config_text=config_text)


def run_study(
    draws: int,
    seed: Optional[int] = None,
    shards: Optional[int] = None,
    address: Optional[str] = None,
    *,
    quick: bool = False,
    config: Optional[str] = None,
    out: Optional[str] = None,
    threads_per_shard: int = 1,
) -> Dict[str, Any]:
    """The audit with a study of ``draws`` draws from ``seed``, its shards flown as Ray
    tasks: returns audit.json as a dict (and writes the report under ``out`` when
    given), the same bytes as ``quadspec audit --draws N --seed S``.

    ``shards`` defaults to the cluster's CPUs over ``threads_per_shard``; each task
    asks Ray for ``threads_per_shard`` CPUs and runs its thread pool at that many
    threads (``RAYON_NUM_THREADS``), so that the tasks share the cores without
    oversubscribing them. ``address`` is passed to ``ray.init`` when Ray is not yet
    initialised (None starts a local Ray; ``"auto"`` joins the running cluster).
    ``config`` is a TOML file (read here, on the driver) whose ``[uncertainty]`` table
    sets the distributions. The nominal audit flies on the driver, in the merge.
    """
    try:
        import ray
    except ImportError as e:  # pragma: no cover - depends on the environment
        raise ImportError(
            "quadspec.distributed.run_study needs Ray: pip install './python[ray]'"
        ) from e
    if threads_per_shard < 1:
        raise ValueError(f"threads_per_shard = {threads_per_shard}: must be at least 1")
    if draws < 1:
        raise ValueError(f"draws = {draws}: a sharded study needs at least one draw")
    if shards is not None and not 1 <= shards <= draws:
        raise ValueError(f"shards = {shards}: must be between 1 and the draws ({draws})")
    if not ray.is_initialized():
        ray.init(address=address)
    if shards is None:
        cpus = int(ray.cluster_resources().get("CPU", 1))
        shards = max(1, min(draws, cpus // threads_per_shard))
    config_text = Path(config).read_text(encoding="utf-8") if config is not None else None
    task = ray.remote(_fly).options(
        num_cpus=threads_per_shard,
        runtime_env={"env_vars": {"RAYON_NUM_THREADS": str(threads_per_shard)}},
    )
    refs = [task.remote(k, shards, draws, seed, quick, config_text) for k in range(1, shards + 1)]
    parts: List[bytes] = ray.get(refs)
    return merge(parts, out, [f"shard {k}/{shards}" for k in range(1, shards + 1)])
