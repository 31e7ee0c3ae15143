"""The cells of a curve set as independent tasks: the same files as one after the other.

Every cell's swarm draws from its own generator (``default_rng([seed, 2])``, built in the
task), and every particle is simulated independently of its batch, so a cell computed in a
worker of a Dask cluster (two worker processes here, the cells in parallel) is the cell
computed here: the set and cell files are compared byte for byte (the ``wall_time_s`` lines
aside, the only thing that says how long a cell took). A worker lost in the middle of a task
costs that task only: the scheduler runs it again, the others run once.
"""

import os
import re
import sys

import numpy as np
import pytest

from damper_control.core import curve_set as cs_mod, curves
from damper_control.optim import executors, objective as ob, runner
from damper_control.optim.margin import MarginSpec

STAMP = '2026-01-01T00:00:00+00:00'
CELLS = [(g, s) for g in 'CE' for s in (30.0, 90.0)]


def _jobs():
    options = runner.pso_options('ours', particles=3, iterations=2)
    return [runner.CellJob(
        ob.CurveProblem(road_grade=g, speed_kmh=s, duration=4.0, discard_s=1.0,
                        road_seeds=(1, 2)),
        options, 'ours', 1, ob.Constraints(0.05), MarginSpec(2.0, 1.0, 3),
        'optimize_curve (test)', STAMP) for g, s in CELLS]


def _write_set(out, jobs, outcomes):
    os.makedirs(runner.stem(str(out)) + '.cells')  # what optimize_curve's check makes
    cell_prov = {}
    for i, outcome in outcomes:
        g, s = CELLS[i]
        prov, _ = runner.write_cell(outcome, runner.cell_paths(str(out), g, s), True)
        cell_prov[cs_mod.cell_key(g, s)] = prov
    cell_prov = {cs_mod.cell_key(g, s): cell_prov[cs_mod.cell_key(g, s)] for g, s in CELLS}
    runner.write_curve_set(str(out), ('C', 'E'), [30.0, 90.0], cell_prov,
                           command=jobs[0].command, model='quarter_car', form='multipoint',
                           limits=jobs[0].limits, default_grade='E', default_speed=None,
                           margin=jobs[0].margin, stamp=STAMP)


def _files(root):
    out = {}
    for d, _, names in os.walk(root):
        for name in names:
            path = os.path.join(d, name)
            data = open(path, 'rb').read()
            out[os.path.relpath(path, root)] = re.sub(rb'wall_time_s: [0-9.e+-]+', b'', data)
    return out


@pytest.mark.slow
def test_cells_as_tasks_on_a_two_process_dask_cluster_write_the_serial_files(tmp_path):
    distributed = pytest.importorskip('distributed')
    jobs = _jobs()
    serial = list(runner.run_cells(jobs, executors.SerialExecutor(), as_tasks=False))
    assert [i for i, _ in serial] == [0, 1, 2, 3]
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, host='127.0.0.1',
                                  dashboard_address=None, processes=True) as cluster:
        with executors.DaskExecutor(cluster.scheduler_address) as ex:
            with distributed.get_task_stream(ex._client) as stream:
                tasks = list(runner.run_cells(jobs, ex, as_tasks=True))
    assert sorted(i for i, _ in tasks) == [0, 1, 2, 3]
    # One task per cell, and both worker processes ran cells.
    cell_tasks = [t for t in stream.data if '_cell_task' in str(t['key'])]
    assert len(cell_tasks) == 4 and len({t['worker'] for t in cell_tasks}) == 2
    _write_set(tmp_path / 'serial' / 'set.yaml', jobs, serial)
    _write_set(tmp_path / 'dask' / 'set.yaml', jobs, tasks)
    a, b = _files(tmp_path / 'serial'), _files(tmp_path / 'dask')
    assert sorted(a) == sorted(b) and len(a) == 1 + 2 * 4
    for name in a:
        assert a[name] == b[name], name
    # The files say what the cells are: the optimizer's results, not copies of one cell.
    cset = cs_mod.load_curve_set(str(tmp_path / 'dask' / 'set.yaml'))
    xs = {i: o.x for i, o in tasks}
    for i, (g, s) in enumerate(CELLS):
        assert np.array_equal(cset.curve(g, s).coefficients, xs[i])
        assert np.array_equal(xs[i], dict(serial)[i].x)
    assert len({cset.cell_provenance[cs_mod.cell_key(g, s)]['best_cost']
                for g, s in CELLS}) == 4


def _flaky(marker_dir, i):
    """Task i; the first attempt of task 0 kills its worker process (a lost worker)."""
    attempts = [n for n in os.listdir(marker_dir) if n.startswith(f'{i}.')]
    open(os.path.join(marker_dir, f'{i}.{len(attempts)}'), 'w').close()
    if i == 0 and not attempts:
        os._exit(1)
    return i * i


def test_a_lost_worker_reruns_only_its_task(tmp_path):
    distributed = pytest.importorskip('distributed')
    cloudpickle = pytest.importorskip('cloudpickle')
    cloudpickle.register_pickle_by_value(sys.modules[__name__])  # the workers lack test/
    try:
        with distributed.LocalCluster(n_workers=2, threads_per_worker=1, host='127.0.0.1',
                                      dashboard_address=None, processes=True) as cluster:
            with executors.DaskExecutor(cluster.scheduler_address) as ex:
                got = dict(ex.map_unordered(_flaky, str(tmp_path), [0, 1, 2, 3]))
    finally:
        cloudpickle.unregister_pickle_by_value(sys.modules[__name__])
    assert got == {0: 0, 1: 1, 2: 4, 3: 9}
    assert sorted(os.listdir(tmp_path)) == ['0.0', '0.1', '1.0', '2.0', '3.0']


def test_cells_as_tasks_in_local_processes_through_the_cli(tmp_path, capsys):
    from damper_control.cli import optimize_curve as cli
    base = ['--duration', '4', '--discard', '1', '--particles', '3', '--iterations', '2',
            '--grades', 'C,E', '--speeds', '30,90', '--default-grade', 'E', '--quiet',
            '--max-travel-rms', '0.05', '--allow-infeasible']
    assert cli.main(base + ['--out', str(tmp_path / 'serial.yaml')]) in (0, 1)
    assert cli.main(base + ['--workers', '2', '--out', str(tmp_path / 'proc.yaml')]) in (0, 1)
    err = capsys.readouterr().err
    assert err.count('sent to processes:2') == 4
    a = cs_mod.load_curve_set(str(tmp_path / 'serial.yaml'))
    b = cs_mod.load_curve_set(str(tmp_path / 'proc.yaml'))
    for g, s in CELLS:
        key = cs_mod.cell_key(g, s)
        assert np.array_equal(a.curve(g, s).coefficients, b.curve(g, s).coefficients)
        pa, pb = (dict(c.cell_provenance[key]) for c in (a, b))
        for p in (pa, pb):
            for k in ('date', 'wall_time_s', 'command'):
                p.pop(k)
        assert pa == pb, key
        for name in ('serial', 'proc'):
            assert curves.load_curve(str(tmp_path / f'{name}.cells' / f'{key}.yaml'))
        hist = [(tmp_path / f'{n}.cells' / f'{key}.history.csv').read_bytes()
                for n in ('serial', 'proc')]
        assert hist[0] == hist[1]
    # The executor changes no result: the serial command reuses the cells made in processes.
    assert cli.main(base + ['--overwrite', '--out', str(tmp_path / 'proc.yaml')]) in (0, 1)
    assert capsys.readouterr().err.count('reused from') == 4


def test_the_options_that_change_no_result_are_left_out_of_the_comparison():
    same = runner.result_command
    assert same('optimize_curve --seed 1 --workers 2 --note x --out s.yaml') == \
        same("optimize_curve --seed 1 --dask tcp://h:1 --out s.yaml --quiet --note='y z'")
    assert same('optimize_curve --seed 1 --out s.yaml') != same('optimize_curve --seed 2 '
                                                                '--out s.yaml')


def test_every_backend_is_an_executor_and_workers_maps_as_scipy_reads_it():
    serial = executors.SerialExecutor()
    assert isinstance(serial, executors.Executor)
    assert isinstance(executors.as_executor(None), executors.SerialExecutor)
    assert isinstance(executors.as_executor(1), executors.SerialExecutor)
    assert executors.as_executor(serial) is serial
    mapped = executors.as_executor(map)
    assert isinstance(mapped, executors.MapExecutor) and isinstance(mapped, executors.Executor)
    assert mapped.map(pow, 2, [1, 3]) == [2, 8]
    assert list(mapped.map_unordered(pow, 2, [1, 3])) == [(0, 2), (1, 8)]
    with executors.as_executor(2) as proc:
        assert isinstance(proc, executors.ProcessExecutor)
        assert isinstance(proc, executors.Executor) and proc.n_chunks == 2
        assert sorted(proc.map_unordered(pow, 2, [1, 2, 3])) == [(0, 2), (1, 4), (2, 8)]
    for bad in (0, -3, 'tcp://x', True):
        with pytest.raises(ob.ObjectiveError):
            executors.as_executor(bad)
