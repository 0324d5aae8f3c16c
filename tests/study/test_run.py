"""Parameter studies: the same table serially, on a spawned process pool and on a
Dask cluster; each point equal to a direct computation; failures, lost workers and re-runs.

The reference of every point is the direct call on the same parameters
(``coupled_modes(build(params), n)``, ``panel.harmonic_response(...)``,
``RigidPanel(...).response()``). SI units, time dependence exp(i omega t).
"""

from __future__ import annotations

import dataclasses
import json
import math
import os

import numpy as np
import pytest
from distributed import Client, LocalCluster
from study_models import (
    MarkedBuild,
    build_flexible,
    build_rigid,
    builds,
)

from skfem_narrowgap import PointForce, coupled_modes
from skfem_narrowgap.study import (
    Harmonic,
    Modes,
    PointResult,
    RigidResponse,
    SchedulerError,
    Study,
    StudyError,
    StudyTable,
    StudyWarning,
    grid,
    point_key,
    run_study,
    zipped,
)
from skfem_narrowgap.study.run import process_pool

GAPS = [3e-3, 10e-3, 50e-3]  # m
MODELS = ["viscothermal", "inviscid"]
#: The physical columns compared between runs (residuals and iteration counts are not).
PHYSICS = ["frequency_hz", "damped_frequency_hz", "damping_ratio", "added_mass_kg",
           "vacuum_frequency_hz", "omega_re_rad_s", "omega_im_rad_s"]


def modes_study(**kwargs) -> Study:
    return Study(build_flexible, grid(h0_m=GAPS, model=MODELS), Modes(n_modes=2), **kwargs)


def assert_same_table(a: StudyTable, b: StudyTable) -> None:
    assert a.column("point").tolist() == b.column("point").tolist()
    assert list(a.column("key")) == list(b.column("key"))
    for name in PHYSICS:
        np.testing.assert_allclose(a.column(name), b.column(name), rtol=1e-12, atol=1e-12,
                                   err_msg=name)
    assert a.column("vacuum_mode").tolist() == b.column("vacuum_mode").tolist()


@pytest.fixture(scope="module")
def serial():
    result = run_study(modes_study())
    assert result.ok, result.failures
    return result


@pytest.fixture(scope="module")
def dask_client():
    """A local Dask cluster of two worker processes, one thread each."""
    with LocalCluster(n_workers=2, processes=True, threads_per_worker=1,
                      dashboard_address=":0") as cluster, Client(cluster) as client:
        yield client


# ---------------------------------------------------------------- points and keys
def test_grid_zipped_and_keys():
    points = grid(h0_m=[3e-3, 1e-2], model=MODELS)
    assert points == [{"h0_m": 3e-3, "model": "viscothermal"},
                      {"h0_m": 3e-3, "model": "inviscid"},
                      {"h0_m": 1e-2, "model": "viscothermal"},
                      {"h0_m": 1e-2, "model": "inviscid"}]
    assert zipped(pressure_pa=[1e5, 1e3], temperature_k=[288.15, 220.0], h0_m=3e-3) == [
        {"pressure_pa": 1e5, "temperature_k": 288.15, "h0_m": 3e-3},
        {"pressure_pa": 1e3, "temperature_k": 220.0, "h0_m": 3e-3}]
    request = {"task": "modes"}
    assert point_key({"h0_m": 0.003}, request) == point_key({"h0_m": 3e-3}, request)
    assert point_key({"h0_m": 0.003, "model": "a"}, request) == \
        point_key({"model": "a", "h0_m": 0.003}, request)
    assert point_key({"h0_m": 0.003}, request) != point_key({"h0_m": 0.0031}, request)
    assert point_key({"h0_m": 0.003}, request) != point_key({"h0_m": 0.003}, {"task": "x"})
    # keys do not depend on the process: the same in a fresh study
    assert modes_study().keys == modes_study().keys
    assert modes_study().keys != modes_study(tag="v2").keys
    assert modes_study().keys != Study(build_flexible, grid(h0_m=GAPS, model=MODELS),
                                       Modes(n_modes=1)).keys


def test_bad_points_and_tasks():
    with pytest.raises(ValueError, match=r"parameter 'h0_m'.* must be finite, got nan"):
        grid(h0_m=[math.nan])
    with pytest.raises(TypeError, match=r"parameter 'h0_m'.*got list"):
        Study(build_flexible, [{"h0_m": [1, 2]}], Modes())
    with pytest.raises(ValueError, match=r"zipped axes must have one length"):
        zipped(a=[1, 2], b=[1, 2, 3])
    with pytest.raises(ValueError, match=r"'status'.* reserved"):
        Study(build_flexible, [{"status": 1}], Modes())
    with pytest.raises(ValueError, match=r"points 0 and 1 are the same point"):
        Study(build_flexible, [{"h0_m": 3e-3}, {"h0_m": 0.003}], Modes())
    with pytest.raises(ValueError, match=r"Modes.n_modes must be an integer >= 1, got 0"):
        Modes(n_modes=0)
    with pytest.raises(ValueError, match=r"Modes.target_hz must be a number in \(0, inf\] "
                                         r"Hz, got -5"):
        Modes(target_hz=-5)
    with pytest.raises(ValueError, match=r"Harmonic.frequency_hz must be one or more "
                                         r"frequencies > 0 Hz"):
        Harmonic([0.0, 5.0], PointForce((0.1, 0.1)))
    with pytest.raises(ValueError, match=r"give at most one of executor, workers and "
                                         r"scheduler, got workers and scheduler"):
        run_study(modes_study(), workers=2, scheduler="tcp://127.0.0.1:1")
    with pytest.raises(ValueError, match=r"workers must be an integer >= 1 .*got 0"):
        run_study(modes_study(), workers=0)
    with pytest.raises(TypeError, match=r"build must pickle"):
        run_study(Study(lambda p: build_flexible(p), [{"h0_m": 3e-3}], Modes()), workers=1)


# ---------------------------------------------------------------- results against direct calls
@pytest.mark.slow
def test_point_equals_direct_call(serial):
    """Every row of the table is the direct coupled_modes on the same parameters."""
    table = serial.table
    assert len(table) == len(GAPS) * len(MODELS) * 2
    assert set(table.column("status")) == {"done"}
    for i, params in enumerate(serial.study.points):
        direct = coupled_modes(build_flexible(params), 2)
        rows = table.where(point=i)
        assert rows.column("mode").tolist() == [0, 1]
        assert rows.column("h0_m").tolist() == [params["h0_m"]] * 2
        np.testing.assert_allclose(rows.column("frequency_hz"), direct.frequency_hz,
                                   rtol=1e-12)
        np.testing.assert_allclose(rows.column("damping_ratio"), direct.damping_ratio,
                                   rtol=0, atol=1e-12)
        np.testing.assert_allclose(rows.column("added_mass_kg"), direct.added_mass,
                                   rtol=1e-12)
        np.testing.assert_allclose(serial.arrays(i)["omega"], direct.omega, rtol=1e-12)
    # the guide's numbers for the 3 mm gap (8 x 8 there, 6 x 6 here): 5.5 Hz, 25 % damping
    first = table.where(point=0, mode=0)
    assert first.column("frequency_hz")[0] == pytest.approx(5.5, abs=0.1)
    assert first.column("damping_ratio")[0] == pytest.approx(0.247, abs=0.01)


def test_harmonic_and_rigid_points_equal_direct_calls():
    freqs = [4.0, 8.0, 12.0]
    load = PointForce((0.3, 0.2))
    task = Harmonic(freqs, load, plate_points=[(0.3, 0.2)], pressure_points=[(0.0, 0.0)],
                    method="direct")
    result = run_study(Study(build_flexible, grid(h0_m=[3e-3, 1e-2]), task)).check()
    t = result.table
    assert len(t) == 2 * len(freqs)
    for i, params in enumerate(result.study.points):
        h = build_flexible(params).harmonic_response(
            freqs, load, plate_points=[(0.3, 0.2)], pressure_points=[(0.0, 0.0)],
            fields=False, method="direct")
        rows = t.where(point=i)
        w = rows.column("w0_p0_re_m") + 1j * rows.column("w0_p0_im_m")
        np.testing.assert_allclose(w, h.w[0][:, 0], rtol=1e-12)
        np.testing.assert_allclose(rows.column("transfer_w0_p0_abs_m_per_n"),
                                   np.abs(h.transfer()[:, 0]), rtol=1e-12)
        p = rows.column("pressure_p0_re_pa") + 1j * rows.column("pressure_p0_im_pa")
        np.testing.assert_allclose(p, h.p[:, 0], rtol=1e-12)
        np.testing.assert_allclose(result.arrays(i)["w0"], h.w[0], rtol=1e-12)
        assert rows.column("method").tolist() == ["direct"] * len(freqs) == [h.method] * 3
    rigid = run_study(Study(build_rigid, grid(h0_m=[3e-3, 1e-2]), RigidResponse())).check()
    for i, params in enumerate(rigid.study.points):
        r = build_rigid(params).response()
        row = next(rigid.table.where(point=i).rows())
        assert row["f_phase_hz"] == pytest.approx(r.f_phase_hz, rel=1e-12)
        assert row["xi_eig"] == pytest.approx(r.xi_eig, rel=1e-12)
        assert row["added_mass"] == pytest.approx(r.added_mass, rel=1e-12)
    # section 3.1 at 3 mm: phase resonance 3.638 Hz (the guide)
    assert rigid.table.column("f_phase_hz")[0] == pytest.approx(3.638, abs=1e-3)


# ---------------------------------------------------------------- serial = pool = Dask
@pytest.mark.slow
def test_spawn_pool_gives_the_serial_table(serial, tmp_path):
    pooled = run_study(modes_study(), tmp_path, workers=2)
    assert pooled.ok and pooled.computed == 6
    assert_same_table(pooled.table, serial.table)
    assert len({r["pid"] for r in pooled.records}) == 2  # both workers took points
    # the stored files give the same table again, computing nothing
    again = run_study(modes_study(), tmp_path)
    assert again.computed == 0 and again.skipped == 6
    assert again.table.columns == pooled.table.columns
    # CSV and JSON round trips
    pooled.table.to_json(tmp_path / "t.json")
    assert StudyTable.read_json(tmp_path / "t.json").columns == pooled.table.columns
    csv = np.genfromtxt(pooled.table.to_csv(tmp_path / "t.csv"), delimiter=",", names=True,
                        dtype=None, encoding="utf-8")
    np.testing.assert_array_equal(csv["frequency_hz"], pooled.table.column("frequency_hz"))


@pytest.mark.slow
def test_dask_gives_the_serial_table(serial, dask_client, tmp_path):
    on_dask = run_study(modes_study(), tmp_path, executor=dask_client.get_executor())
    assert on_dask.ok and on_dask.computed == 6
    assert_same_table(on_dask.table, serial.table)
    address = dask_client.scheduler.address
    again = run_study(modes_study(tag="by address"), tmp_path / "b", scheduler=address)
    assert_same_table_values = again.table.column("frequency_hz")
    np.testing.assert_allclose(assert_same_table_values, serial.table.column("frequency_hz"),
                               rtol=1e-12)


# ---------------------------------------------------------------- failures and re-runs
def marked_study(marker_dir, **kwargs) -> Study:
    return Study(MarkedBuild(str(marker_dir), **kwargs), grid(h0_m=GAPS), Modes())


def test_failing_point_is_reported_and_rerun_alone(tmp_path):
    markers = tmp_path / "markers"
    markers.mkdir()
    out = tmp_path / "out"
    seen = []
    first = run_study(marked_study(markers, bad_h0_m=10e-3), out,
                      progress=lambda i, n, left: seen.append((i, n, left)))
    assert [f["params"] for f in first.failures] == [{"h0_m": 10e-3}]
    failure = first.failures[0]
    assert failure["error_type"] == "RuntimeError"
    assert "deliberate failure at h0 = 0.01 m" in failure["error"]
    assert 'raise RuntimeError(f"deliberate failure' in failure["traceback"]
    saved = json.loads((out / "failed" / f"{failure['key']}.json").read_text())
    assert saved["params"] == {"h0_m": 0.01} and "Traceback" in saved["traceback"]
    assert [s[:2] for s in seen] == [(1, 3), (2, 3), (3, 3)] and seen[-1][2] == 0
    table = first.table
    assert table.column("status").tolist() == ["done", "failed", "done"]
    assert np.isnan(table.column("frequency_hz")[1])
    assert table.column("error")[1].startswith("RuntimeError: deliberate failure")
    with pytest.raises(StudyError, match=r"(?s)1 of 3 points failed.*point 1 \{'h0_m': 0.01\}"):
        first.check()
    assert builds(markers) == 2
    # the re-run builds the failed point only
    second = run_study(marked_study(markers, bad_h0_m=10e-3), out).check()
    assert (second.computed, second.skipped) == (1, 2)
    assert builds(markers) == 3 and builds(markers, 10e-3) == 1
    assert not any((out / "failed").iterdir())
    np.testing.assert_allclose(second.table.column("frequency_hz"),
                               [coupled_modes(build_flexible({"h0_m": h}), 1).frequency_hz[0]
                                for h in GAPS], rtol=1e-12)


# all three points may be lost with the pool (then the run warns that every point failed)
@pytest.mark.filterwarnings("ignore::skfem_narrowgap.study.StudyWarning")
@pytest.mark.slow
def test_dead_pool_worker_loses_only_running_points(tmp_path):
    """A local pool worker that dies breaks the pool (BrokenProcessPool): the points it
    takes with it are reported as failed, the finished ones are kept, and the re-run
    completes the study."""
    markers = tmp_path / "markers"
    markers.mkdir()
    first = run_study(marked_study(markers, bad_h0_m=3e-3, how="exit"), tmp_path / "out",
                      workers=2)
    lost = first.failures
    assert lost and {f["error_type"] for f in lost} == {"BrokenProcessPool"}
    assert {"h0_m": 3e-3} in [f["params"] for f in lost]
    assert "a worker process died" in lost[0]["error"]
    done_first = len(GAPS) - len(lost)
    built = builds(markers)  # a lost point may have been built before the pool broke
    second = run_study(marked_study(markers, bad_h0_m=3e-3, how="exit"), tmp_path / "out",
                       workers=2).check()
    assert (second.computed, second.skipped) == (len(lost), done_first)
    assert builds(markers) == built + len(lost)  # the finished points are not built again


@pytest.mark.slow
def test_killed_dask_worker_is_retried_by_dask(dask_client, tmp_path):
    """Dask reschedules the tasks of a worker that died (up to
    distributed.scheduler.allowed-failures = 3 deaths per task): the point that killed its
    worker on the first attempt completes in the same run, on a restarted or other worker."""
    markers = tmp_path / "markers"
    markers.mkdir()
    result = run_study(marked_study(markers, bad_h0_m=10e-3, how="exit"), tmp_path / "out",
                       executor=dask_client.get_executor()).check()
    assert result.computed == 3
    assert (markers / "attempted-0.01").exists()   # the first attempt died
    assert builds(markers) == 3                     # each point built once to completion


@pytest.mark.slow
def test_killed_worker_is_a_failed_point(tmp_path):
    """With no retries allowed, Dask raises KilledWorker for the point: it is reported as a
    failed point, the others complete, and the re-run completes it."""
    import dask

    markers = tmp_path / "markers"
    markers.mkdir()
    out = tmp_path / "out"
    config = {"distributed.scheduler.allowed-failures": 0,
              "distributed.scheduler.worker-saturation": 1.0}  # one task per worker thread
    with dask.config.set(config), LocalCluster(
            n_workers=2, processes=True, threads_per_worker=1,
            dashboard_address=":0") as cluster, Client(cluster) as client:
        first = run_study(marked_study(markers, bad_h0_m=10e-3, how="exit"), out,
                          executor=client.get_executor())
        assert [f["params"] for f in first.failures] == [{"h0_m": 10e-3}]
        assert first.failures[0]["error_type"] == "KilledWorker"
        assert "allowed-failures" in first.failures[0]["error"]
        assert builds(markers) == 2
        # the re-run on the same client computes the point again (not the erred task)
        second = run_study(marked_study(markers, bad_h0_m=10e-3, how="exit"), out,
                           executor=client.get_executor()).check()
    assert (second.computed, second.skipped) == (1, 2)
    assert builds(markers) == 3


# ---------------------------------------------------------------- nothing lost
@dataclasses.dataclass(frozen=True)
class Rows:
    """A task returning the given columns (for the table's edge cases)."""

    columns: tuple = ()

    def request(self) -> dict:
        return {"columns": [list(c) for c in self.columns]}

    def __call__(self, model) -> PointResult:
        return PointResult({name: list(values) for name, values in self.columns})


def no_model(params: dict) -> None:
    return None


def test_unstorable_columns_fail_their_point_not_the_run(tmp_path):
    """A task column that cannot be stored (complex) fails its point, with its parameters,
    when the task returns; a point without rows and a column named like a reserved one are
    kept in the table."""
    with pytest.warns(StudyWarning, match=r"every point of the study failed \(2 of 2\)"):
        bad = run_study(Study(no_model, grid(h0_m=[1e-3, 2e-3]), Rows((("x", (1j,)),))),
                        tmp_path / "bad")
    assert [f["params"] for f in bad.failures] == [{"h0_m": 1e-3}, {"h0_m": 2e-3}]
    assert "split it into x_re and x_im" in bad.failures[0]["error"]
    assert len(list((tmp_path / "bad" / "failed").glob("*.json"))) == 2
    empty = run_study(Study(no_model, grid(h0_m=[1e-3]), Rows((("mode", ()),)))).check()
    assert len(empty.table) == 1 and empty.table.column("status").tolist() == ["done"]
    assert np.isnan(empty.table.column("mode")[0])
    clash = run_study(Study(no_model, grid(h0_m=[1e-3]),
                            Rows((("status", ("mine",)), ("h0_m", (5.0,)))))).check()
    row = next(clash.table.rows())
    assert (row["status"], row["result_status"], row["result_h0_m"]) == ("done", "mine", 5.0)


def test_unreachable_scheduler_names_the_address():
    import dask

    with dask.config.set({"distributed.comm.timeouts.connect": "1s"}), \
            pytest.raises(SchedulerError, match=r"cannot reach the Dask scheduler at "
                                                r"'tcp://127.0.0.1:1'.*Nothing was computed"):
        run_study(Study(no_model, grid(h0_m=[1e-3]), Rows((("x", (1.0,)),))),
                  scheduler="tcp://127.0.0.1:1")


# ---------------------------------------------------------------- shared pools, each point seen
@pytest.mark.slow
def test_one_process_pool_shared_by_two_studies(serial):
    """``process_pool``: two studies on one pool of spawned processes (started once) give the
    serial tables; leaving the block shuts the pool down; workers < 1 is refused."""
    rigid = Study(build_rigid, grid(h0_m=GAPS), RigidResponse())
    with process_pool(2) as pool:
        modes = run_study(modes_study(), executor=pool).check()
        rigid_result = run_study(rigid, executor=pool).check()
    assert_same_table(modes.table, serial.table)
    assert rigid_result.table.column("f_phase_hz").tolist() == [
        build_rigid({"h0_m": h}).response().f_phase_hz for h in GAPS]
    pids = {r["pid"] for r in modes.records + rigid_result.records}
    assert 1 <= len(pids) <= 2 and os.getpid() not in pids
    with pytest.raises(RuntimeError, match="after shutdown"):
        pool.submit(int)
    with pytest.raises(ValueError, match=r"workers must be an integer >= 1 \(local "
                                         r"processes\), got 0"):
        with process_pool(0):
            pass


def test_on_point_sees_each_point_computed_in_the_run(tmp_path):
    """``on_point(i, record)``: once per point computed, done or failed, with its position and
    record, after it is stored; not for the points a re-run finds done."""
    study = Study(build_rigid, grid(h0_m=GAPS), RigidResponse())
    seen = []

    def on_point(i, record):
        assert (tmp_path / "out" / "points" / f"{record['key']}.json").exists()
        seen.append((i, record))

    result = run_study(study, tmp_path / "out", on_point=on_point)
    assert [i for i, _ in seen] == [0, 1, 2]
    assert [r for _, r in seen] == result.records
    assert [r["params"]["h0_m"] for _, r in seen] == GAPS
    again = []
    assert run_study(study, tmp_path / "out", on_point=lambda i, r: again.append(i)).skipped == 3
    assert again == []
    failed = []
    with pytest.warns(StudyWarning, match="AttributeError"):
        run_study(Study(no_model, grid(h0_m=[1e-3]), RigidResponse()),
                  on_point=lambda i, r: failed.append((i, r["status"], r["error_type"])))
    assert failed == [(0, "failed", "AttributeError")]


@pytest.mark.slow
def test_leaving_the_pool_ends_a_study_running_in_another_thread():
    """A study running on a ``process_pool`` from another thread when the block is left (an
    error, Ctrl-C): its points not started are cancelled and reported as failed
    (``CancelledError``), and it returns instead of waiting for them for ever."""
    import threading
    from concurrent.futures import ThreadPoolExecutor

    study = Study(build_rigid, grid(h0_m=list(np.linspace(3e-3, 50e-3, 60))), RigidResponse())
    first = threading.Event()
    with ThreadPoolExecutor(1) as thread:
        with process_pool(1) as pool:
            running = thread.submit(run_study, study, executor=pool,
                                    on_point=lambda i, r: first.set())
            assert first.wait(timeout=120)
        result = running.result(timeout=120)
    done = [r for r in result.records if r["status"] == "done"]
    assert 1 <= len(done) < 60
    assert {f["error_type"] for f in result.failures} == {"CancelledError"}
