"""DaskCluster on a LocalCluster on loopback: the same rows as the process pool, row for row."""

import csv
import dataclasses
import json
import logging

import dask
import pytest
from distributed import LocalCluster
from sweep_cases import CLI_ARGS, KILLER, KILLER_SCHEME, as_written, run_or_die

from vs_drake.cli import main
from vs_drake.scenario import load_scenario
from vs_drake.sweeps import dask_cluster
from vs_drake.sweeps.dask_cluster import ClusterError, DaskCluster
from vs_drake.sweeps.plan import SweepPoint


@pytest.fixture(scope="module")
def cluster():
    # allowed-failures = 0: a run that kills one worker is a KilledWorker at once.
    with (
        dask.config.set({"distributed.scheduler.allowed-failures": 0}),
        LocalCluster(
            n_workers=2,
            threads_per_worker=1,
            processes=True,
            host="127.0.0.1",
            dashboard_address=None,
            silence_logs=logging.CRITICAL,
        ) as local_cluster,
    ):
        assert local_cluster.scheduler_address.startswith("tcp://127.0.0.1:")
        yield local_cluster


def run_all(address, points):
    with DaskCluster(address) as cluster:
        assert "(2 workers)" in cluster.describe()
        rows = [(point.key, as_written(figures)) for point, figures in cluster.run(points)]
    assert sorted(k for k, _ in rows) == sorted(p.key for p in points)  # each once
    return dict(rows)


def test_cluster_rows_equal_the_in_process_runs(cluster, plan, in_process_figures):
    assert run_all(cluster.scheduler_address, plan.points) == in_process_figures


def test_cluster_and_process_pool_write_the_same_file_row_for_row(cluster, tmp_path):
    for name, where in (("pool", ["--workers", "2"]), ("dask", ["--scheduler"])):
        where = where + [cluster.scheduler_address] if name == "dask" else where
        assert main(["sweep", *CLI_ARGS, *where, "--out", str(tmp_path / f"{name}.csv")]) == 0

    def rows(name):
        with open(tmp_path / f"{name}.csv", newline="") as stream:
            table = list(csv.reader(stream))
        wall = table[0].index("wall_s")
        return [row[:wall] + row[wall + 1 :] for row in table]

    assert len(rows("pool")) == 13  # header + 3 K x 2 schemes x 2 seeds
    assert rows("dask") == rows("pool")


def test_a_run_that_raises_on_the_cluster_is_an_error_row(cluster, plan, in_process_figures):
    data = dataclasses.asdict(load_scenario("fig5a", ["t_final=3"]))
    data["d"] = -1  # no plan makes this; the worker's own validation refuses it
    bad = SweepPoint((("K", "10.0"), ("scheme", "proposed")), 7, json.dumps(data), json.dumps(data))
    rows = run_all(cluster.scheduler_address, [*plan.points[:3], bad])
    assert rows[bad.key]["verdict"] == "error"
    assert rows[bad.key]["error"] == "ScenarioError: d: must be an integer in [0, 10000], got -1"
    assert {k: rows[k] for k in in_process_figures if k in rows} == {
        p.key: in_process_figures[p.key] for p in plan.points[:3]
    }


def test_an_unreachable_scheduler_is_one_error():
    with pytest.raises(ClusterError, match=r"--scheduler tcp://127.0.0.1:9: cannot connect"):
        DaskCluster("tcp://127.0.0.1:9", connect_timeout_s=0.5).__enter__()


def test_a_run_that_kills_its_workers_becomes_an_error_row(cluster, plan, monkeypatch):
    # Last in this module: the cluster restarts the killed worker, which takes a moment.
    monkeypatch.setattr(dask_cluster, "run_point", run_or_die)
    killer = next(p for p in plan.points if KILLER in p.key[0] and KILLER_SCHEME in p.key[0])
    rows = run_all(cluster.scheduler_address, [killer, plan.points[0]])
    assert rows[killer.key]["verdict"] == "error"
    assert rows[killer.key]["error"].startswith("the run killed its Dask workers")
    assert rows[plan.points[0].key]["verdict"] == "stable"
