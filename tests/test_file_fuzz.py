"""Hostile input files: every mutant is refused with one line naming the field or the file (exit
2, nothing written), or taken; never a traceback. A seeded sample of
``benchmarks/fuzz_files.py`` (``file_mutator``), then the defects it found, one test each."""

from __future__ import annotations

import os
import re
import subprocess
import sys

import pytest
import torch
import yaml
from episode_loop.graph import write_episode_file
from episode_loop.tasks.motion_sync import episode_setup
from episodes import near_goal
from file_mutator import (
    POLICY,
    SCENARIOS,
    Case,
    _Payload,
    bad_urdfs,
    command,
    judge,
    node,
    run_case,
    write_bag,
)
from spacegnc_util.core.dataclass_io import read_yaml

#: A few seeds of each kind (the seeds of a ``fuzz_files.py`` run are kind-interleaved).
SAMPLE = [*(('scenario', s) for s in (0, 10, 20, 30)), *(('policy', s) for s in (1, 6, 11)),
          *(('bag', s) for s in (2, 7, 12)), *(('episode', s) for s in (0, 2)),
          *(('urdf', s) for s in (1, 3))]


@pytest.mark.parametrize(('kind', 'seed'), SAMPLE)
def test_a_mutant_is_refused_on_one_line_or_taken(kind, seed, tmp_path):
    case = run_case(kind, seed, tmp_path, node_timeout=12.0)
    assert not case.problem, (case.problem, case.what, case.target, case.output[-3000:])


def mc(tmp_path, *argv: str) -> Case:
    """``spacegnc mc ARGV --out DIR`` in process, judged."""
    case = Case('mc', 0, target=' '.join(argv))
    out = tmp_path / 'out'
    case.code, stdout, stderr = command(['mc', *argv, '--out', str(out)], timeout=300.0)
    case.output = stdout + stderr
    judge(case, out, stderr=stderr)
    return case


def refused(case: Case, *names: str) -> str:
    """The one error line of a case refused with exit 2, naming each of ``names``."""
    assert case.code == 2 and not case.problem, (case.problem, case.output[-3000:])
    (line,) = [x for x in case.output.splitlines() if x.strip()]
    assert all(name in line for name in names), line
    return line


def test_a_policy_pickle_carrying_code_is_refused_and_its_code_never_runs(tmp_path):
    marker = tmp_path / 'pwned'
    path = tmp_path / 'evil.pt'
    torch.save({'format': 'spacegnc-policy/1', 'meta': _Payload(marker)}, path)
    line = refused(mc(tmp_path, 'motion_sync', '--guidance', str(path), '--runs', '1'),
                   'guidance', str(path), 'not a weights-only torch file')
    assert not marker.exists(), line
    # The payload is real: an unsafe load runs it.
    torch.load(path, weights_only=False)
    assert marker.exists()


@pytest.mark.parametrize('what', ['bomb', 'deep', 'utf8', 'overflow', 'yaml_error'])
def test_a_hostile_scenario_file_is_one_line_naming_it(tmp_path, what):
    """Before: the alias bomb took all memory (the campaign's digest writes the file out),
    100 000 ``[`` and the 1e308 duration (the guidance-period check overflows) were tracebacks,
    bytes that are not UTF-8 named no file, and PyYAML's errors spanned four lines."""
    text = (SCENARIOS / 'motion_sync.yaml').read_text()
    path = tmp_path / 'hostile.yaml'
    files = {'bomb': yaml.safe_dump({**yaml.safe_load(text), 'description': bomb('x')}).encode(),
             'deep': (text + 'x: ' + '[' * 100_000 + ']' * 100_000 + '\n').encode(),
             'utf8': text.encode() + b'\n# \xff\xfe\n',
             'overflow': text.replace('duration: 420.0', 'duration: 1.0e+308').encode(),
             'yaml_error': text.encode() + b'\nfixed: [1\nseed: 2\n'}
    path.write_bytes(files[what])
    reasons = {'bomb': 'alias bomb', 'deep': 'nested too deeply', 'utf8': 'not UTF-8 text',
               'overflow': 'duration: 1e+308: out of range',
               'yaml_error': "expected ',' or ']'"}
    refused(mc(tmp_path, str(path), '--runs', '1'), reasons[what],
            *(() if what == 'overflow' else (str(path),)))


def test_a_file_that_is_no_regular_file_or_holds_itself_is_refused_at_once(tmp_path):
    fifo = tmp_path / 'fifo.yaml'
    os.mkfifo(fifo)                    # reading it would block for ever
    for path, reason in ((fifo, 'not a regular file'), ('/dev/zero', 'not a regular file'),
                         (tmp_path / 'none.yaml', 'no such file')):
        with pytest.raises(ValueError, match=f'episode_file: cannot read {path}: {reason}'):
            read_yaml(path, 'episode_file')
    loop = tmp_path / 'loop.yaml'
    loop.write_text('a: &a [1, *a]\n')
    with pytest.raises(ValueError, match='an alias makes it hold itself'):
        read_yaml(loop, 'scenario')


def bomb(leaf: object) -> list:
    """Lists sharing their parts: 10^9 values in a few hundred bytes of YAML or pickle."""
    value = [leaf] * 10
    for _ in range(8):
        value = [value] * 10
    return value


@pytest.mark.parametrize(('key', 'value'), [('activation', ['tanh']),
                                            ('observation_layout', 3), ('hidden', bomb(1))])
def test_a_policy_with_metadata_of_the_wrong_kind_under_a_valid_digest_is_refused(
        tmp_path, key, value):
    """Anyone can compute a digest. Before: a list for the activation and a number for the
    layout were TypeErrors (tracebacks); a bomb in the metadata took all memory computing the
    digest (so no digest is computed for it here either: the loader refuses it before)."""
    from drl_guidance.core.policy import policy_digest

    data = torch.load(POLICY, map_location='cpu', weights_only=True)
    meta = {**{k: v for k, v in data['meta'].items() if k != 'digest'}, key: value}
    meta['digest'] = 'sha256:0' if key == 'hidden' else policy_digest(meta, data['actor'])
    path = tmp_path / 'forged.pt'
    torch.save({**data, 'meta': meta}, path)
    refused(mc(tmp_path, 'motion_sync', '--guidance', str(path), '--runs', '1'),
            'guidance', str(path))


@pytest.mark.parametrize('label', ['nan_mass', 'long_name', 'relative'])
def test_a_bad_urdf_path_is_one_line_from_mc_and_from_a_node(tmp_path, label):
    """Before: urdfdom's own 'Error:' lines (a dozen for a NaN mass) came around the error, and
    a name longer than the system takes was an OSError traceback."""
    value = bad_urdfs(tmp_path / 'urdf')[label]
    scenario = tmp_path / 'urdf.yaml'
    scenario.write_text(yaml.safe_dump({'system': 'motion_sync', 'fixed': {
        'duration': 3.0, 'servicer': {'urdf': value}}}))
    refused(mc(tmp_path, str(scenario), '--runs', '1'), 'spacegnc: error: ')
    episode = tmp_path / 'episode.yaml'
    data = yaml.safe_load(write_episode_file(episode_setup(near_goal()), tmp_path).read_text())
    data['plant']['config']['servicer']['urdf'] = value
    episode.write_text(yaml.safe_dump(data))
    case = Case('urdf', 0)
    case.code, case.output = node('space_manipulator_dynamics', 'plant_sim', episode, 60.0)
    judge(case, node_run=True)
    assert case.code == 2 and not case.problem, case.output


def test_a_bag_whose_metadata_is_nested_too_deep_reads_from_its_mcap(tmp_path):
    """Before: 100 000 ``[`` in metadata.yaml were a RecursionError out of ``bag info``."""
    bag = tmp_path / 'episode'
    write_bag(bag)
    (bag / 'metadata.yaml').write_text('[' * 100_000 + ']' * 100_000)
    code, stdout, stderr = command(['bag', 'info', str(bag)], timeout=60.0)
    assert code == 0 and 'Messages:    300' in stdout, stderr


def test_the_command_line_is_the_in_process_one(tmp_path):
    """The real ``spacegnc`` process on one hostile file: one line on stderr, exit 2."""
    path = tmp_path / 'bad.yaml'
    path.write_bytes(b'system: motion_sync\n\xff')
    done = subprocess.run([sys.executable, '-m', 'spacegnc.cli', 'mc', str(path), '--out',
                           str(tmp_path / 'out')], capture_output=True, text=True, timeout=120)
    assert done.returncode == 2
    assert re.fullmatch(r'spacegnc: error: scenario: cannot read \S+: .*\n', done.stderr)
    assert not (tmp_path / 'out').exists()
