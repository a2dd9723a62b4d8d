"""The results store: durable rows, a torn last line dropped, no duplicate on resume."""

import subprocess
import sys

import numpy as np
import pytest
from monte_carlo.core.results import ResultsStore, read_rows, unescape

COLUMNS = ('run', 'seed', 'success', 'cause', 'traceback')


def test_rows_survive_a_torn_write_and_resume_continues(tmp_path):
    store = ResultsStore(tmp_path, COLUMNS, resume=False)
    store.append({'run': 0, 'seed': 11, 'success': True, 'cause': '',
                  'series': {'t': np.arange(3.0), 'along': np.ones(3)}})
    trace = 'Traceback (most recent call last):\n  File "x", line 1\nValueError: a\\b, "c"'
    store.append({'run': 1, 'seed': 12, 'success': False, 'cause': 'error', 'traceback': trace})
    with (tmp_path / 'results.csv').open('a') as stream:
        stream.write('2,13,Tr')                         # killed in the middle of a row
    assert [row['run'] for row in read_rows(tmp_path / 'results.csv')] == ['0', '1']
    store.close()
    with pytest.raises(ValueError, match='already holds a campaign'):
        ResultsStore(tmp_path, COLUMNS, resume=False)
    resumed = ResultsStore(tmp_path, COLUMNS, resume=True)
    assert resumed.done() == {0, 1}
    resumed.append({'run': 2, 'seed': 13, 'success': True, 'cause': ''})
    rows = read_rows(tmp_path / 'results.csv')
    assert [row['run'] for row in rows] == ['0', '1', '2']
    assert unescape(rows[1]['traceback']) == trace
    assert np.load(tmp_path / 'series' / 'run_00000.npz')['along'].tolist() == [1.0] * 3
    resumed.close()
    with pytest.raises(ValueError, match='has columns'):
        ResultsStore(tmp_path, ('run', 'success'), resume=True)


def test_two_campaigns_never_write_one_folder(tmp_path):
    script = ('import sys, time; from monte_carlo.core.results import ResultsStore; '
              'store = ResultsStore(sys.argv[1], ("run",), resume=False); '
              'print("open", flush=True); time.sleep(60)')
    holder = subprocess.Popen([sys.executable, '-c', script, str(tmp_path)],
                              stdout=subprocess.PIPE, text=True)
    try:
        assert holder.stdout.readline().strip() == 'open'
        with pytest.raises(ValueError, match='another campaign is running'):
            ResultsStore(tmp_path, ('run',), resume=True)
    finally:
        holder.kill()
        holder.wait()
    assert ResultsStore(tmp_path, ('run',), resume=True).done() == set()
