"""A seeded mutator over the files spacegnc reads, and the promise each mutant is checked against.

Shared by ``test_file_fuzz.py`` (a short seeded sample) and ``benchmarks/fuzz_files.py`` (as many
cases as asked). Hypothesis is not in the pinned environment; this draws from one
``random.Random(seed)`` per case, so a case is replayed from its seed alone.

The inputs, each mutated from a good file (:class:`Mutator`: a value in the YAML tree replaced
by a hostile one, a key dropped or added, the text cut, bytes flipped or not UTF-8, an alias
bomb, deep nesting; for binary files bytes flipped, zeroed, cut, repeated):

- ``scenario``: a shipped campaign file, to ``spacegnc mc FILE --runs 1``;
- ``episode``: an episode file (``spacegnc launch --write-only`` writes one), to one node,
  ``spacegnc run PKG NODE --ros-args -p episode_file:=FILE``, in its own process;
- ``urdf``: the episode file's or a scenario's ``servicer.urdf`` made a hostile path (missing,
  a directory, a device, empty, binary, cut, NaN mass, too long a name, a loop of links);
- ``policy``: the shipped policy file damaged, its metadata given hostile values under a valid
  digest (anyone can compute one), or a pickle carrying code (it would create a file), to
  ``spacegnc mc motion_sync --guidance FILE``;
- ``bag``: a recorded bag's MCAP damaged, or its ``metadata.yaml`` mutated, to ``spacegnc bag
  info`` and ``spacegnc bag repair``.

The promise (:func:`judge`): the command exits 2 with one line that names the field or the file,
or takes the file (exit 0; a node still running when its time is up), never a traceback, never
another exit code; after exit 2, ``--out`` does not exist (nothing a later ``--resume`` could
trust); a pickled payload never runs.
"""

from __future__ import annotations

import contextlib
import copy
import io
import math
import os
import random
import re
import shutil
import signal
import subprocess
import tempfile
import traceback
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import yaml
from episode_loop.graph import executable, fresh_domain_id, write_episode_file
from episode_loop.tasks.motion_sync import episode_setup
from episodes import near_goal
from spacegnc.cli import main
from spacegnc_util.core.dataclass_io import check_expansion

REPO = Path(__file__).resolve().parents[1]
SCENARIOS = REPO / 'src' / 'monte_carlo' / 'scenarios'
POLICY = REPO / 'src' / 'drl_guidance' / 'drl_guidance' / 'policies' / 'motion_sync_ppo.pt'
URDF = REPO / 'src' / 'space_manipulator_dynamics' / 'space_manipulator_dynamics' / 'urdf' / \
    'servicer_7dof.urdf'
KINDS = ('scenario', 'episode', 'urdf', 'policy', 'bag')
#: The episode's nodes: (package, executable, the section of the episode file it reads).
NODES = (('space_manipulator_dynamics', 'plant_sim', 'plant'),
         ('target_sim', 'target_sim', 'target'), ('navigation', 'nav_noise', 'navigation'),
         ('ctc_controller', 'ctc_controller', 'controller'),
         ('drl_guidance', 'guidance', 'guidance'), ('episode_loop', 'episode_monitor', 'monitor'))
#: Values a mutated field takes: wrong types, the edges of numbers, odd strings and containers.
HOSTILE = (None, True, -1, 0, 1, 2**63, -2**64, 1e308, -1e308, math.nan, math.inf, -math.inf,
           '', 'x' * 5000, '../../../../etc/passwd', '1e3', [], {}, [1, 2, 3],
           {'zz_unknown': 1}, [[[[[]]]]], 0.1, -0.0)
#: A line that names what is wrong: ``<field or file>: <reason>`` (the field may be dotted,
#: indexed, a path or ``policy_file PATH``).
NAMED = re.compile(r'^(spacegnc: error: )?[\w./\[\]:-]+( \S+)?: \S')


@dataclass
class Case:
    """One mutant and what the command did with it."""

    kind: str
    seed: int
    what: str = ''              # the mutation
    target: str = ''            # the command (or node) it went to
    code: int | str = ''        # exit code, 'running' (a node that took the file), 'timeout'
    output: str = ''            # what it printed
    problem: str = ''           # the broken promise ('' if none)


class Mutator:
    """Seeded mutations of YAML text, of YAML trees and of bytes."""

    def __init__(self, seed: int) -> None:
        self.rng = random.Random(seed)

    def hostile(self) -> Any:
        return copy.deepcopy(self.rng.choice(HOSTILE))

    def tree(self, data: Any, under: tuple = ()) -> tuple[Any, str]:
        """One node of ``data`` (under the path ``under`` if it has one) replaced, dropped,
        given an unknown key, or nested too deep."""
        data = copy.deepcopy(data)
        paths = [p for p in _paths(data) if p[:len(under)] == under] or list(_paths(data))
        path = self.rng.choice(paths)
        parent = _at(data, path[:-1]) if path else None
        op = self.rng.choice(('replace', 'replace', 'replace', 'drop', 'unknown', 'deep',
                              'bomb'))
        if not path:
            value = self.hostile()
            return value, f'the whole document -> {_short(value)}'
        key = path[-1]
        if op == 'drop' and isinstance(parent, dict):
            del parent[key]
            return data, f'{_dotted(path)} dropped'
        if op == 'unknown' and isinstance(_at(data, path), dict):
            _at(data, path)[self.rng.choice(('zz_unknown', 7, 'Duration'))] = self.hostile()
            return data, f'{_dotted(path)} given an unknown key'
        if op == 'bomb':              # shared lists: dumped as anchors and aliases
            value = ['x'] * 10
            for _ in range(8):
                value = [value] * 10
            parent[key] = value
            return data, f'{_dotted(path)} -> an alias bomb (10^9 values)'
        if op == 'deep':              # as deep as YAML's own dumper goes (the text goes deeper)
            parent[key] = value = json_nested(50)
            return data, f'{_dotted(path)} -> a list nested 50 deep'
        parent[key] = value = self.hostile()
        return data, f'{_dotted(path)} -> {_short(value)}'

    def text(self, text: str) -> tuple[bytes, str]:
        """The YAML text cut, with bytes flipped, not UTF-8, an alias bomb, tabs, or empty."""
        raw = text.encode()
        op = self.rng.choice(('cut', 'flip', 'utf8', 'bomb', 'deep', 'tabs', 'empty',
                              'garbage'))
        if op == 'cut':
            at = self.rng.randrange(len(raw))
            return raw[:at], f'cut at byte {at} of {len(raw)}'
        if op == 'flip':
            return self.bytes_flip(raw)
        if op == 'utf8':
            at = self.rng.randrange(len(raw))
            return raw[:at] + b'\xff\xfe\xc3' + raw[at:], f'not UTF-8 at byte {at}'
        if op == 'bomb':
            lines = ['a0: &a0 [x, x, x, x, x, x, x, x, x, x]']
            lines += [f'a{i}: &a{i} [{", ".join([f"*a{i - 1}"] * 10)}]' for i in range(1, 9)]
            return ('\n'.join(lines) + '\n' + text).encode(), 'alias bomb (10^9 leaves) on top'
        if op == 'deep':
            return (text + '\ndeep: ' + '[' * 100_000 + ']' * 100_000 + '\n').encode(), \
                'a list nested 100 000 deep appended'
        if op == 'tabs':
            return text.replace('  ', '\t').encode(), 'indented with tabs'
        if op == 'empty':
            return b'', 'empty'
        return raw + b'\n: - [ {{ !!python/object:os.system "touch x"\n', 'garbage line appended'

    def bytes_flip(self, raw: bytes) -> tuple[bytes, str]:
        data = bytearray(raw)
        count = self.rng.choice((1, 8, 64))
        for _ in range(count):
            data[self.rng.randrange(len(data))] ^= 1 << self.rng.randrange(8)
        return bytes(data), f'{count} bits flipped'

    def binary(self, raw: bytes) -> tuple[bytes, str]:
        """Bytes flipped, a range zeroed or repeated, or the file cut."""
        op = self.rng.choice(('flip', 'zero', 'cut', 'repeat'))
        at = self.rng.randrange(len(raw))
        size = self.rng.choice((1, 16, 4096))
        if op == 'flip':
            return self.bytes_flip(raw)
        if op == 'zero':
            return raw[:at] + bytes(size) + raw[at + size:], f'{size} bytes zeroed at {at}'
        if op == 'cut':
            return raw[:at], f'cut at byte {at} of {len(raw)}'
        return raw[:at] + raw[at:at + size] * 3 + raw[at:], f'{size} bytes repeated at {at}'

    def yaml_file(self, text: str, under: tuple = ()) -> tuple[bytes, str]:
        """Mostly a tree mutation (``under`` a path when given), else a text one."""
        if self.rng.random() < 0.7:
            data, what = self.tree(yaml.safe_load(text), under)
            return yaml.safe_dump(data, sort_keys=False).encode(), what
        return self.text(text)


def _paths(data: Any, prefix: tuple = ()):
    yield prefix
    if isinstance(data, dict):
        for key, value in data.items():
            yield from _paths(value, (*prefix, key))
    elif isinstance(data, list):
        for index, value in enumerate(data):
            yield from _paths(value, (*prefix, index))


def _at(data: Any, path: tuple) -> Any:
    for key in path:
        data = data[key]
    return data


def _dotted(path: tuple) -> str:
    return ''.join(f'[{p}]' if isinstance(p, int) else f'.{p}' for p in path).lstrip('.') or '.'


def json_nested(depth: int) -> list:
    value: list = [1]
    for _ in range(depth - 1):
        value = [value]
    return value


def _short(value: Any) -> str:
    text = repr(value)
    return text if len(text) <= 40 else f'{text[:30]}... ({len(text)} chars)'


# --- running the commands ---------------------------------------------------------------------

class _Timeout(BaseException):
    """Raised in the fuzzing process when one in-process command runs past its time."""


def command(argv: list[str], timeout: float) -> tuple[int | str, str, str]:
    """``spacegnc ARGV`` in this process (imports paid once): its exit code (or ``timeout``, or
    ``traceback``), what it printed to stdout and to stderr (descriptor 2 included: native
    libraries write there); an exception that escapes is what the command would have died of,
    with its traceback."""
    out, err = io.StringIO(), io.StringIO()

    def expire(signum: int, frame: object) -> None:
        raise _Timeout

    previous = signal.signal(signal.SIGALRM, expire)
    signal.setitimer(signal.ITIMER_REAL, timeout)
    saved = os.dup(2)
    with tempfile.TemporaryFile() as native:
        os.dup2(native.fileno(), 2)
        try:
            with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
                code: int | str = main(argv)
        except _Timeout:
            code = 'timeout'
        except SystemExit as exc:
            code = exc.code if isinstance(exc.code, int) else 1
        except BaseException:                   # what `spacegnc` would die of
            code = 'traceback'
            err.write(traceback.format_exc())
        finally:
            signal.setitimer(signal.ITIMER_REAL, 0)
            signal.signal(signal.SIGALRM, previous)
            os.dup2(saved, 2)
            os.close(saved)
        native.seek(0)
        err.write(native.read().decode(errors='replace'))
    return code, out.getvalue(), err.getvalue()


def node(package: str, name: str, episode_file: Path, timeout: float) -> tuple[int | str, str]:
    """The node started as ``spacegnc run`` starts it, on a free domain: its exit code, or
    ``running`` if it took the file (stopped with SIGINT after ``timeout`` s), and its output."""
    env = {**os.environ, 'ROS_DOMAIN_ID': str(fresh_domain_id()),
           'ROS_AUTOMATIC_DISCOVERY_RANGE': 'LOCALHOST', 'PYTHONUNBUFFERED': '1'}
    argv = [str(executable('spacegnc', 'spacegnc')), 'run', package, name, '--ros-args', '-p',
            f'episode_file:={episode_file}']
    process = subprocess.Popen(argv, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, env=env,
                               stdin=subprocess.DEVNULL, start_new_session=True, text=True,
                               errors='replace')
    try:
        out, _ = process.communicate(timeout=timeout)
        return process.returncode, out
    except subprocess.TimeoutExpired:
        os.killpg(process.pid, signal.SIGINT)
        try:
            out, _ = process.communicate(timeout=10)
        except subprocess.TimeoutExpired:
            os.killpg(process.pid, signal.SIGKILL)
            out, _ = process.communicate()
        return 'running', out


def judge(case: Case, out_dir: Path | None = None, node_run: bool = False,
          stderr: str | None = None) -> None:
    """Set ``case.problem`` to the first promise the outcome breaks (module docstring): the
    lines judged are the node's output, or the command's ``stderr``."""
    text = case.output
    lines = [line for line in (text if stderr is None else stderr).splitlines() if line.strip()]
    if 'Traceback (most recent call last)' in text or case.code == 'traceback':
        case.problem = 'traceback'
    elif case.code == 'timeout':
        case.problem = 'no answer in time (a file that runs forever?)'
    elif case.code == 2:
        errors = [line for line in lines if ('[FATAL]' in line if node_run
                                             else line.startswith('spacegnc: error: '))]
        message = (errors[0].split(']: ', 1)[-1] if node_run else errors[0]) if errors else ''
        if len(errors) != 1 or len(lines) != 1:
            case.problem = f'exit 2 with {len(errors)} error lines of {len(lines)}'
        elif not NAMED.match(message):
            case.problem = 'exit 2 naming no field or file'
        elif out_dir is not None and out_dir.exists():
            case.problem = f'exit 2 but {out_dir.name}/ was written'
    elif case.code not in ((0, 'running') if node_run else (0,)):
        case.problem = f'exit {case.code}'


# --- the cases --------------------------------------------------------------------------------

def bad_urdfs(folder: Path) -> dict[str, str]:
    """Hostile values of ``servicer.urdf``: what each is -> the value."""
    folder.mkdir(parents=True, exist_ok=True)
    text = URDF.read_text()
    files = {'empty.urdf': '', 'binary.urdf': '\x00\x01\xff' * 100,
             'cut.urdf': text[:len(text) // 2],
             'nan_mass.urdf': re.sub(r'<mass value="[^"]*"', '<mass value="nan"', text),
             'no_joints.urdf': '<robot name="r"><link name="base"/></robot>'}
    for name, content in files.items():
        (folder / name).write_text(content)
    loop = folder / 'loop.urdf'
    if not loop.is_symlink():
        loop.symlink_to(loop)
    values = {name.split('.')[0]: str(folder / name) for name in files}
    return {**values, 'missing': str(folder / 'missing.urdf'), 'directory': str(folder),
            'device': '/dev/zero', 'loop': str(loop), 'long_name': 'a' * 5000 + '.urdf',
            'unknown_model': 'servicer_9dof', 'relative': '../../../../etc/passwd'}


def run_case(kind: str, seed: int, work: Path, node_timeout: float = 20.0) -> Case:
    """Mutate one input of ``kind`` from ``seed``, hand it to its command, judge the outcome."""
    case, mutator = Case(kind, seed), Mutator(seed)
    folder = work / f'{kind}_{seed}'
    shutil.rmtree(folder, ignore_errors=True)
    folder.mkdir(parents=True)
    RUNNERS[kind](case, mutator, folder, node_timeout)
    return case


def _scenario(case: Case, mutator: Mutator, folder: Path, node_timeout: float) -> None:
    source = mutator.rng.choice(sorted(p for p in SCENARIOS.glob('*.yaml')
                                       if p.stem != 'docking'))
    data, case.what = mutator.yaml_file(source.read_text())
    path = folder / source.name
    path.write_bytes(data)
    _mc(case, folder, [str(path), '--runs', '1'])


def _mc(case: Case, folder: Path, argv: list[str]) -> None:
    out = folder / 'out'
    case.target = f'spacegnc mc {" ".join(argv)}'
    case.code, stdout, stderr = command(['mc', *argv, '--out', str(out)], timeout=600.0)
    case.output = stdout + stderr
    judge(case, out, stderr=stderr)


def _episode_file(folder: Path) -> tuple[Path, dict]:
    path = write_episode_file(episode_setup(near_goal(duration=3.0)), folder)
    return path, yaml.safe_load(path.read_text())


def _episode(case: Case, mutator: Mutator, folder: Path, node_timeout: float) -> None:
    path, data = _episode_file(folder)
    package, name, section = mutator.rng.choice(NODES)
    text = path.read_text()
    if mutator.rng.random() < 0.8:
        tree, case.what = mutator.tree(data, (section,))
        path.write_text(yaml.safe_dump(tree, sort_keys=False))
    else:
        raw, case.what = mutator.text(text)
        path.write_bytes(raw)
    _node(case, package, name, path, node_timeout)


def _node(case: Case, package: str, name: str, path: Path, timeout: float) -> None:
    case.target = f'spacegnc run {package} {name}'
    case.code, case.output = node(package, name, path, timeout)
    judge(case, node_run=True)


def _urdf(case: Case, mutator: Mutator, folder: Path, node_timeout: float) -> None:
    label, value = mutator.rng.choice(sorted(bad_urdfs(folder / 'urdf').items()))
    case.what = f'servicer.urdf -> {label}'
    if mutator.rng.random() < 0.5:          # a campaign's fixed servicer
        path = folder / 'urdf.yaml'
        path.write_text(yaml.safe_dump({'system': 'motion_sync', 'fixed': {
            'duration': 3.0, 'servicer': {'urdf': value}}}))
        _mc(case, folder, [str(path), '--runs', '1'])
        return
    path, data = _episode_file(folder)
    package, name, section = mutator.rng.choice(
        [n for n in NODES if n[2] in ('plant', 'controller', 'monitor')])
    for found in _paths(data):
        if found and found[0] == section and found[-1] == 'urdf':
            _at(data, found[:-1])['urdf'] = value
    path.write_text(yaml.safe_dump(data, sort_keys=False))
    _node(case, package, name, path, node_timeout)


def _policy(case: Case, mutator: Mutator, folder: Path, node_timeout: float) -> None:
    import torch
    from drl_guidance.core.policy import policy_digest

    path = folder / 'policy.pt'
    op = mutator.rng.choice(('bytes', 'meta', 'meta', 'pickle'))
    marker = folder / 'pwned'
    if op == 'bytes':
        data, case.what = mutator.binary(POLICY.read_bytes())
        path.write_bytes(data)
    elif op == 'meta':
        data = torch.load(POLICY, map_location='cpu', weights_only=True)
        meta, case.what = mutator.tree(data['meta'])
        if isinstance(meta, dict):
            meta = {**meta, 'digest': ''}
            meta['digest'] = _digest(policy_digest, meta, data['actor'])
        case.what += ' (digest recomputed)'
        torch.save({**data, 'meta': meta}, path)
    else:
        torch.save({'format': 'spacegnc-policy/1', 'meta': _Payload(marker)}, path)
        case.what = 'a pickle whose load would run os.system (touch a file)'
    _mc(case, folder, ['motion_sync', '--guidance', str(path), '--runs', '1', '--duration',
                       '3'])
    if marker.exists():
        case.problem = 'the pickled payload ran'


def _digest(digest: Callable, meta: dict, actor: dict) -> str:
    """The digest a forger computes for hostile metadata (none when it cannot be computed, or
    would take all memory: an alias bomb's, which the loader refuses before it tries)."""
    try:
        check_expansion(meta, 'meta', limit=100_000)
        return digest({k: v for k, v in meta.items() if k != 'digest'}, actor)
    except Exception:
        return 'not computable'


class _Payload:
    """Pickles to ``os.system('touch MARKER')``: what a crafted policy file would run."""

    def __init__(self, marker: Path) -> None:
        self.marker = marker

    def __reduce__(self) -> tuple:
        return os.system, (f'touch {self.marker}',)


def _bag(case: Case, mutator: Mutator, folder: Path, node_timeout: float) -> None:
    bag = folder / 'episode'
    write_bag(bag)
    if mutator.rng.random() < 0.75:
        file = bag / 'episode_0.mcap'
        data, case.what = mutator.binary(file.read_bytes())
    else:
        file = bag / 'metadata.yaml'
        data, case.what = mutator.yaml_file(file.read_text())
    file.write_bytes(data)
    case.what = f'{file.name}: {case.what}'
    for verb in ('info', 'repair'):
        case.target = f'spacegnc bag {verb}'
        case.code, stdout, stderr = command(['bag', verb, str(bag)], timeout=120.0)
        case.output = stdout + stderr
        judge(case, stderr=stderr)
        if case.problem:
            return


def write_bag(path: Path, messages: int = 300) -> None:
    """A small bag (clock messages in chunks of 1 KiB) as the recorder writes one."""
    from episode_bags import BagWriter
    from rosbags.typesys import Stores, get_typestore

    store = get_typestore(Stores.ROS2_JAZZY)
    clock, stamp = store.types['rosgraph_msgs/msg/Clock'], store.types[
        'builtin_interfaces/msg/Time']
    with BagWriter(path, chunk_size=1024) as writer:
        writer.add_topic('/clock', 'rosgraph_msgs/msg/Clock')
        for i in range(messages):
            data = store.serialize_cdr(clock(clock=stamp(sec=i // 100, nanosec=i % 100 * 10**7)),
                                       'rosgraph_msgs/msg/Clock')
            writer.write('/clock', bytes(data), i * 10**7)


RUNNERS: dict[str, Callable[[Case, Mutator, Path, float], None]] = {
    'scenario': _scenario, 'episode': _episode, 'urdf': _urdf, 'policy': _policy, 'bag': _bag}
