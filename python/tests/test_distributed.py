"""quadspec.distributed: the audit's Monte Carlo study in shards, flown as Ray tasks on
a local Ray and merged by the Rust merge, equals the single run byte for byte.

Ray is optional: without it the Ray test skips, unless QUADSPEC_REQUIRE_RAY=1 (CI),
which makes a missing Ray a failure. The CLI is found as in test_quadspec.py.
"""

from __future__ import annotations

import os
import subprocess
from pathlib import Path

import pytest

import quadspec
from quadspec import distributed

from test_quadspec import CLI

if os.environ.get("QUADSPEC_REQUIRE_RAY") == "1":
    import ray  # noqa: F401 - a missing Ray fails here
ray = pytest.importorskip("ray")

# A small quick study: 8 draws in 4 shards of 2.
DRAWS, SEED, SHARDS = 8, 7, 4


@pytest.fixture(scope="module")
def local_ray():
    ray.init(num_cpus=2, include_dashboard=False, log_to_driver=False)
    yield
    ray.shutdown()


def single_run_audit_json(tmp_path: Path) -> bytes:
    """audit.json of one process: the CLI's when there is one, else the bindings'."""
    out = tmp_path / "single"
    if CLI is not None:
        subprocess.run(
            [str(CLI), "audit", "--quick", "--draws", str(DRAWS), "--seed", str(SEED), "--out", str(out)],
            check=True,
            capture_output=True,
        )
    else:
        quadspec.audit(str(out), quick=True, draws=DRAWS, seed=SEED)
    return (out / "audit.json").read_bytes()


def test_a_study_in_four_ray_shards_equals_the_single_run_byte_for_byte(local_ray, tmp_path):
    out = tmp_path / "ray"
    report = distributed.run_study(draws=DRAWS, seed=SEED, shards=SHARDS, quick=True, out=str(out))
    merged = (out / "audit.json").read_bytes()
    assert merged == single_run_audit_json(tmp_path)
    assert report["uncertainty"]["draws"] == DRAWS
    assert report["uncertainty"]["seed"] == SEED


def test_bad_study_sizes_are_refused_before_any_task(local_ray):
    with pytest.raises(ValueError, match="between 1 and the draws"):
        distributed.run_study(draws=2, shards=3, quick=True)
    with pytest.raises(ValueError, match="at least one draw"):
        distributed.run_study(draws=0, quick=True)


def test_shards_merge_without_ray_and_a_missing_one_is_named(tmp_path):
    parts = [distributed.run_shard(k, 2, draws=4, seed=SEED, quick=True) for k in (1, 2)]
    assert all(isinstance(p, bytes) for p in parts)
    with pytest.raises(ValueError, match="missing shard 1 of 2"):
        distributed.merge(parts[1:], str(tmp_path / "never"))
    with pytest.raises(ValueError, match="doubled"):
        distributed.merge([parts[0], parts[0], parts[1]])
    assert not (tmp_path / "never").exists()
    merged = distributed.merge(list(reversed(parts)))
    assert merged == quadspec.audit(None, quick=True, draws=4, seed=SEED)
