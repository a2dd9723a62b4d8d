"""Record and replay as real processes on a private ROS_DOMAIN_ID: recorder, replay, spacegnc.

A small publisher process sends sensor_msgs/JointState, nav_msgs/Odometry and rosgraph_msgs/Clock
at 100 Hz, numbered so that every message can be checked; the installed ``recorder`` records
them and is stopped with SIGINT, SIGTERM or SIGKILL; the bag is read back with rosbags and with
mcap + mcap_ros2 (both independent of the writer's code). The installed ``replay`` plays it at
rate 2 into a listener process, which must get the same bytes, in order, in about half the time.
Every child runs with a timeout and is killed in ``finally``.
"""

from __future__ import annotations

import ast
import contextlib
import itertools
import json
import os
import resource
import shutil
import signal
import subprocess
import sys
import time
from collections.abc import Callable, Iterator
from pathlib import Path

import pytest
import yaml
from episode_bags import BagWriter, info, read_messages, repair
from episode_loop.graph import executable
from mcap.reader import make_reader
from mcap.stream_reader import StreamReader
from mcap_ros2.decoder import DecoderFactory
from rosbags.highlevel import AnyReader
from rosbags.typesys import Stores, get_typestore

REPO = Path(__file__).resolve().parents[1]
TOPICS = {'/servicer/joint_states': 'sensor_msgs/msg/JointState',
          '/servicer/base/odom': 'nav_msgs/msg/Odometry',
          '/clock': 'rosgraph_msgs/msg/Clock'}
N = 200                      # messages per topic: 2 s at 100 Hz
TS = get_typestore(Stores.ROS2_JAZZY)

# Publishes message i of each topic every 10 ms, once every topic has a subscriber (reliable,
# transient local and a history of all of them, so discovery cannot lose the first ones).
PUBLISHER = r"""
import sys, time
import rclpy
from nav_msgs.msg import Odometry
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import JointState

count, period = int(sys.argv[1]), float(sys.argv[2])
rclpy.init()
node = rclpy.create_node('publisher')
qos = QoSProfile(depth=count, reliability=ReliabilityPolicy.RELIABLE,
                 durability=DurabilityPolicy.TRANSIENT_LOCAL)
pubs = [node.create_publisher(t, n, qos) for t, n in
        ((JointState, 'servicer/joint_states'), (Odometry, 'servicer/base/odom'),
         (Clock, '/clock'))]
deadline = time.monotonic() + 30
while not all(p.get_subscription_count() for p in pubs):
    if time.monotonic() > deadline:
        sys.exit('publisher: no subscriber within 30 s')
    time.sleep(0.02)
time.sleep(0.3)
start = time.monotonic()
for i in range(count):
    stamp = (1000 + i // 100, (i % 100) * 10_000_000)
    js = JointState(name=['j1', 'j2'], position=[float(i), -float(i)], velocity=[0.5 * i, 0.0])
    js.header.stamp.sec, js.header.stamp.nanosec = stamp
    odom = Odometry(child_frame_id='base')
    odom.header.frame_id = 'world'
    odom.pose.pose.position.x = float(i)
    odom.twist.twist.angular.z = -0.25 * i
    odom.pose.covariance[0] = float(i)
    clock = Clock()
    clock.clock.sec, clock.clock.nanosec = stamp
    for pub, msg in zip(pubs, (js, odom, clock)):
        pub.publish(msg)
    print(i + 1, flush=True)
    time.sleep(max(0.0, start + (i + 1) * period - time.monotonic()))
for pub in pubs:
    pub.wait_for_all_acked(rclpy.duration.Duration(seconds=5))
"""

# Subscribes raw to the three topics; writes (topic, monotonic receive time, hex) lines to
# argv[1] once it has argv[2] messages (or after argv[3] s).
LISTENER = r"""
import json, sys, time
import rclpy
from nav_msgs.msg import Odometry
from rclpy.qos import QoSProfile, ReliabilityPolicy
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import JointState

out, expected, timeout = sys.argv[1], int(sys.argv[2]), float(sys.argv[3])
rclpy.init()
node = rclpy.create_node('listener')
got = []
qos = QoSProfile(depth=1000, reliability=ReliabilityPolicy.RELIABLE)
for kind, name in ((JointState, '/servicer/joint_states'), (Odometry, '/servicer/base/odom'),
                   (Clock, '/clock')):
    node.create_subscription(kind, name, lambda data, name=name: got.append(
        (name, time.monotonic(), data.hex())), qos, raw=True)
print('ready', flush=True)
deadline = time.monotonic() + timeout
while len(got) < expected and time.monotonic() < deadline:
    rclpy.spin_once(node, timeout_sec=0.05)
with open(out, 'w') as f:
    json.dump(got, f)
"""

_domains = itertools.count()


def fresh_env() -> dict[str, str]:
    """Environment for one test's processes: its own DDS domain, discovery on this host.

    Domains 215..232: clear of tools/test's 1..100, of other suites' and of Linux's ephemeral
    ports (a domain's DDS ports start at 7400 + 250 * domain).
    """
    domain = 215 + (os.getpid() + next(_domains)) % 18
    return {**os.environ, 'ROS_DOMAIN_ID': str(domain),
            'ROS_AUTOMATIC_DISCOVERY_RANGE': 'LOCALHOST', 'PYTHONUNBUFFERED': '1'}


class Processes:
    """Children of one test: started in their own session, always killed at the end."""

    def __init__(self, env: dict[str, str], log_dir: Path) -> None:
        self.env, self.log_dir, self.children = env, log_dir, {}

    def start(self, name: str, argv: list[str], preexec=None) -> subprocess.Popen:
        log = (self.log_dir / f'{name}.log').open('w')
        child = subprocess.Popen(argv, env=self.env, stdout=log, stderr=subprocess.STDOUT,
                                 stdin=subprocess.DEVNULL, start_new_session=True,
                                 preexec_fn=preexec)
        log.close()
        self.children[name] = child
        return child

    def python(self, name: str, script: str, *args: object) -> subprocess.Popen:
        return self.start(name, [sys.executable, '-c', script, *map(str, args)])

    def node(self, name: str, *ros_args: str, preexec=None) -> subprocess.Popen:
        return self.start(name, [str(executable('episode_bags', name)), '--ros-args',
                                 *ros_args], preexec)

    def log(self, name: str) -> str:
        return (self.log_dir / f'{name}.log').read_text(errors='replace')

    def wait(self, name: str, timeout: float) -> int:
        try:
            return self.children[name].wait(timeout=timeout)
        except subprocess.TimeoutExpired:
            pytest.fail(f'{name} still running after {timeout} s:\n{self.log(name)[-3000:]}')

    def wait_for(self, condition, what: str, timeout: float = 30.0) -> None:
        deadline = time.monotonic() + timeout
        while not condition():
            if time.monotonic() > deadline:
                logs = {n: self.log(n)[-1500:] for n in self.children}
                pytest.fail(f'no {what} within {timeout} s: {logs}')
            time.sleep(0.05)

    def kill_all(self) -> None:
        for child in self.children.values():
            if child.poll() is None:
                os.killpg(child.pid, signal.SIGKILL)
                child.wait()


@pytest.fixture
def processes(tmp_path) -> Iterator[Processes]:
    procs = Processes(fresh_env(), tmp_path)
    try:
        yield procs
    finally:
        procs.kill_all()


def record(procs: Processes, bag: Path, count: int, stop: signal.Signals,
           chunk_size: int = 16384) -> subprocess.Popen:
    """Record ``count`` messages per topic; stop the recorder with ``stop`` once published."""
    recorder = procs.node('recorder', '--params-file',
                          str(REPO / 'src/episode_bags/config/recorder.yaml'),
                          '-p', f'output:={bag}', '-p', f'chunk_size:={chunk_size}')
    procs.python('publisher', PUBLISHER, count, 0.01)
    assert procs.wait('publisher', 60) == 0, procs.log('publisher')
    time.sleep(0.5)                 # the last messages are acknowledged; let them be written
    os.kill(recorder.pid, stop)
    return recorder


@pytest.fixture(scope='module')
def recorded(tmp_path_factory) -> Path:
    """A bag of N messages per topic, recorder stopped with SIGINT."""
    tmp = tmp_path_factory.mktemp('recorded')
    procs = Processes(fresh_env(), tmp)
    try:
        bag = tmp / 'episode'
        record(procs, bag, N, signal.SIGINT)
        assert procs.wait('recorder', 20) == 0, procs.log('recorder')
        assert f'wrote {bag}: {3 * N} messages on 3 topics' in procs.log('recorder')
        assert 'Failed to publish log message' not in procs.log('recorder')
        return bag
    finally:
        procs.kill_all()


def test_rosbags_reads_every_published_message_of_the_recording(recorded):
    assert sorted(p.name for p in recorded.iterdir()) == ['episode_0.mcap', 'metadata.yaml']
    with AnyReader([recorded]) as reader:      # also checks the RIHS01 hashes of the schemas
        assert {c.topic: (c.msgtype, c.msgcount) for c in reader.connections} == {
            topic: (kind, N) for topic, kind in TOPICS.items()}
        seen = {topic: [] for topic in TOPICS}
        stamps = []
        for connection, stamp, raw in reader.messages():
            seen[connection.topic].append(reader.deserialize(raw, connection.msgtype))
            stamps.append(stamp)
    assert stamps == sorted(stamps)
    for i, (js, odom, clock) in enumerate(zip(*seen.values(), strict=True)):
        assert js.name == ['j1', 'j2'] and list(js.position) == [i, -i]
        assert list(js.velocity) == [0.5 * i, 0.0]
        assert (js.header.stamp.sec, js.header.stamp.nanosec) == (1000 + i // 100,
                                                                  i % 100 * 10_000_000)
        assert odom.header.frame_id == 'world' and odom.child_frame_id == 'base'
        assert odom.pose.pose.position.x == i and odom.twist.twist.angular.z == -0.25 * i
        assert odom.pose.covariance[0] == i
        assert (clock.clock.sec, clock.clock.nanosec) == (js.header.stamp.sec,
                                                          js.header.stamp.nanosec)


def test_mcap_reads_the_recording_ros2msg_schemas_and_cdr_with_the_publishers_qos(recorded):
    with (recorded / 'episode_0.mcap').open('rb') as stream:
        reader = make_reader(stream, validate_crcs=True, decoder_factories=[DecoderFactory()])
        assert reader.get_header().profile == 'ros2'
        summary = reader.get_summary()
        assert {s.name: s.encoding for s in summary.schemas.values()} == {
            kind: 'ros2msg' for kind in TOPICS.values()}
        assert {c.topic: c.message_encoding for c in summary.channels.values()} == {
            topic: 'cdr' for topic in TOPICS}
        assert {c.compression for c in summary.chunk_indexes} == {'zstd'}
        for channel in summary.channels.values():
            (offer,) = yaml.safe_load(channel.metadata['offered_qos_profiles'])
            assert (offer['reliability'], offer['durability']) == ('reliable', 'transient_local')
        xs = [d.pose.pose.position.x for _, c, _, d in reader.iter_decoded_messages()
              if c.topic == '/servicer/base/odom']
        statistics = summary.statistics
    assert xs == [float(i) for i in range(N)]
    meta = yaml.safe_load((recorded / 'metadata.yaml').read_text())
    meta = meta['rosbag2_bagfile_information']
    assert (meta['version'], meta['storage_identifier'], meta['message_count']) == (9, 'mcap',
                                                                                    3 * N)
    assert meta['relative_file_paths'] == ['episode_0.mcap']
    # the bag's span, as its messages' receive times give it: about the publisher's (N - 1)
    # sleeps of 10 ms (shorter when its first messages queue); no upper bound, which would
    # time the machine, not the recorder (a stalled publisher once made it 25 s)
    span = statistics.message_end_time - statistics.message_start_time
    assert meta['duration']['nanoseconds'] == span > 1.5e9
    assert {t['topic_metadata']['name']: (t['topic_metadata']['type'], t['message_count'])
            for t in meta['topics_with_message_count']} == {
        topic: (kind, N) for topic, kind in TOPICS.items()}


def test_sigterm_also_closes_the_bag(processes, tmp_path):
    bag = tmp_path / 'term'
    record(processes, bag, 30, signal.SIGTERM)
    assert processes.wait('recorder', 20) == 0, processes.log('recorder')
    summary = info(bag)
    assert summary.complete and summary.message_count == 90


def test_sigkill_loses_only_the_chunk_in_progress(processes, tmp_path):
    bag = tmp_path / 'killed'
    recorder = processes.node('recorder', '-p', f'output:={bag}', '-p', 'chunk_size:=4096')
    publisher = processes.python('publisher', PUBLISHER, 1000, 0.01)
    # Kill mid-stream, once metadata.yaml (rewritten at every chunk) counts 300 messages.
    processes.wait_for(lambda: _committed(bag) >= 300, 'chunks on disk', timeout=45.0)
    os.kill(recorder.pid, signal.SIGKILL)
    assert processes.wait('recorder', 10) == -signal.SIGKILL
    assert publisher.poll() is None, 'the kill must come mid-stream'
    # mcap reads every complete chunk, then stops at the cut.
    decoded = _mcap_decode_until_cut(bag / 'killed_0.mcap')
    positions = [list(d.position) for topic, d in decoded if topic == '/servicer/joint_states']
    assert len(positions) >= 100 and len(decoded) >= 300
    assert positions == [[i, -i] for i in range(len(positions))]     # a prefix, in order
    # spacegnc bag info works on it from the MCAP alone.
    (bag / 'metadata.yaml').unlink()
    shown = subprocess.run([str(executable('spacegnc', 'spacegnc')), 'bag', 'info',
                            str(bag)], capture_output=True, text=True, timeout=60,
                           env=processes.env)
    assert shown.returncode == 0, shown.stderr
    assert 'INCOMPLETE' in shown.stdout
    assert f'Messages:    {len(decoded)}' in shown.stdout
    # And repaired, rosbags reads it.
    assert repair(bag).message_count == len(decoded)
    with AnyReader([bag]) as reader:
        assert sum(c.msgcount for c in reader.connections) == len(decoded)


@contextlib.contextmanager
def small_disk(folder: Path, kind: str) -> Iterator[Callable[[], None] | None]:
    """A disk of 128 KiB: a tmpfs mounted on ``folder`` (root; skipped elsewhere), or, for
    ``file_size_limit``, RLIMIT_FSIZE on the recorder (its writes past 128 KiB fail with EFBIG,
    SIGXFSZ ignored); yields the recorder's ``preexec_fn``."""
    folder.mkdir()
    if kind == 'file_size_limit':
        def limit() -> None:
            signal.signal(signal.SIGXFSZ, signal.SIG_IGN)
            resource.setrlimit(resource.RLIMIT_FSIZE, (128 << 10, 128 << 10))
        yield limit
        return
    mounted = subprocess.run(['mount', '-t', 'tmpfs', '-o', 'size=128k', 'tmpfs', str(folder)],
                             capture_output=True, text=True)
    if mounted.returncode:
        pytest.skip(f'cannot mount a tmpfs here: {mounted.stderr.strip()}')
    try:
        yield None
    finally:
        subprocess.run(['umount', '-l', str(folder)], capture_output=True)


@pytest.mark.parametrize('kind', ['tmpfs', 'file_size_limit'])
def test_a_full_disk_stops_the_recorder_with_one_line_and_every_chunk_reads(processes, tmp_path,
                                                                           kind):
    """Record onto a 128 KiB disk until it is full: the recorder exits 1 with one fatal line
    naming the bag and the messages kept, the MCAP is cut back to its last complete chunk, and
    every message of those chunks reads, in order, with episode_bags, mcap and (repaired on
    another disk) rosbags. Before: the write's OSError escaped the callback, a traceback, and
    the bag's close failed with a second one."""
    with small_disk(tmp_path / 'disk', kind) as preexec:
        bag = tmp_path / 'disk' / 'full'
        processes.node('recorder', '-p', f'output:={bag}', '-p', 'chunk_size:=4096', '-p',
                       'compression:=none', preexec=preexec)
        processes.python('publisher', PUBLISHER, 1000, 0.005)
        assert processes.wait('recorder', 60) == 1, processes.log('recorder')
        log = processes.log('recorder')
        fatal = [line for line in log.splitlines() if '[FATAL]' in line]
        assert len(fatal) == 1 and 'Traceback' not in log, log
        reason = 'No space left on device' if kind == 'tmpfs' else 'File too large'
        assert f'{bag}: cannot write ({reason}): recording stopped; the ' in fatal[0]
        kept = int(fatal[0].split('; the ')[1].split()[0])
        summary = info(bag)
        assert not summary.complete and summary.message_count == kept > 100
        assert 'no footer' in summary.problem                 # cut at a record boundary
        joints = [m for m in read_messages(bag) if m.topic == '/servicer/joint_states']
        positions = [list(TS.deserialize_cdr(m.data, m.type).position) for m in joints]
        assert positions == [[i, -i] for i in range(len(positions))]     # a prefix, in order
        assert len(_mcap_decode_until_cut(bag / 'full_0.mcap')) == kept
        copy = tmp_path / 'copy'
        shutil.copytree(bag, copy)
    assert repair(copy).message_count == kept
    with AnyReader([copy]) as reader:
        assert sum(c.msgcount for c in reader.connections) == kept


def test_replay_at_rate_2_sends_the_same_messages_in_about_half_the_time(recorded, processes,
                                                                        tmp_path):
    out = tmp_path / 'heard.json'
    listener = processes.python('listener', LISTENER, out, 3 * N, 60)
    processes.wait_for(lambda: 'ready' in processes.log('listener'), 'listener')
    replay = processes.node('replay', '--params-file',
                            str(REPO / 'src/episode_bags/config/replay.yaml'),
                            '-p', f'bag:={recorded}', '-p', 'rate:=2.0',
                            '-p', 'wait_for_subscribers:=1', '-p', 'delay:=0.2')
    assert processes.wait('replay', 60) == 0, processes.log('replay')
    assert processes.wait('listener', 30) == 0, processes.log('listener')
    assert replay.returncode == listener.returncode == 0
    heard = json.loads(out.read_text())
    expected = {topic: [] for topic in TOPICS}
    for message in read_messages(recorded):
        expected[message.topic].append(message.data.hex())
    got = {topic: [h for t, _, h in heard if t == topic] for topic in TOPICS}
    assert got == expected                      # every message, bytes equal, in order
    recorded_s = info(recorded).duration_ns / 1e9
    arrival = [t for _, t, _ in heard]
    wall = max(arrival) - min(arrival)
    assert 0.35 * recorded_s < wall < 0.8 * recorded_s, (wall, recorded_s)


def test_spacegnc_bag_play_synthesises_clock_and_exits_0_then_2_on_bad_input(
        recorded, processes, tmp_path):
    # A bag without /clock: the joint states of the recording, bytes and log times as they are.
    clockless = tmp_path / 'clockless'
    topic = '/servicer/joint_states'
    with BagWriter(clockless) as writer:
        writer.add_topic(topic, TOPICS[topic])
        log_times = []
        for message in read_messages(recorded, [topic]):
            writer.write(topic, message.data, message.log_time_ns)
            log_times.append(message.log_time_ns)
    out = tmp_path / 'heard.json'
    processes.python('listener', LISTENER, out, 2 * N, 60)
    processes.wait_for(lambda: 'ready' in processes.log('listener'), 'listener')
    spacegnc = str(executable('spacegnc', 'spacegnc'))
    played = subprocess.run([spacegnc, 'bag', 'play', str(clockless), '--rate', '8',
                             '--wait-for-subscribers', '1', '--delay', '0.2'],
                            capture_output=True, text=True, timeout=60, env=processes.env)
    assert played.returncode == 0, played.stderr
    assert f'played {N} messages' in played.stderr + played.stdout
    assert processes.wait('listener', 30) == 0, processes.log('listener')
    heard = json.loads(out.read_text())
    clocks = [TS.deserialize_cdr(bytes.fromhex(h), TOPICS['/clock'])
              for t, _, h in heard if t == '/clock']
    assert [c.clock.sec * 10**9 + c.clock.nanosec for c in clocks] == log_times
    assert len([t for t, _, _ in heard if t == topic]) == N
    for argv, needle in ((['bag', 'info', '/nonexistent'], '/nonexistent'),
                         (['bag', 'play', str(recorded), '--rate', '0'], 'rate')):
        bad = subprocess.run([spacegnc, *argv], capture_output=True, text=True, timeout=60,
                             env=processes.env)
        assert bad.returncode == 2 and bad.stdout == ''
        assert bad.stderr.count('\n') == 1 and needle in bad.stderr, bad.stderr


def test_only_episode_bags_imports_a_bag_library():
    """STYLE.md, Bags: one module family owns bag I/O (tests read with the other library)."""
    bag_libraries = {'mcap', 'mcap_ros2', 'rosbags'}
    owner = REPO / 'src/episode_bags/episode_bags'
    offenders = []
    for path in sorted((REPO / 'src').glob('*/*/**/*.py')):
        if owner in path.parents or '/test/' in str(path.relative_to(REPO)):
            continue
        for node in ast.walk(ast.parse(path.read_text(encoding='utf-8'))):
            names = ([a.name for a in node.names] if isinstance(node, ast.Import) else
                     [node.module] if isinstance(node, ast.ImportFrom) and node.level == 0
                     and node.module else [])
            offenders += [f'{path.relative_to(REPO)}:{node.lineno}: {name}' for name in names
                          if name.split('.')[0] in bag_libraries]
    assert not offenders, offenders


def _committed(bag: Path) -> int:
    try:
        meta = yaml.safe_load((bag / 'metadata.yaml').read_text())
        return meta['rosbag2_bagfile_information']['message_count']
    except (OSError, TypeError, KeyError, yaml.YAMLError):
        return 0


def _mcap_decode_until_cut(file: Path) -> list[tuple[str, object]]:
    """(topic, decoded message) of every message mcap's stream reader reads before the cut."""
    factory, schemas, channels, decoders, out = DecoderFactory(), {}, {}, {}, []
    with file.open('rb') as stream:
        try:
            for record in StreamReader(stream, validate_crcs=True).records:
                kind = type(record).__name__
                if kind == 'Schema':
                    schemas[record.id] = record
                elif kind == 'Channel':
                    channels[record.id] = record.topic
                    decoders[record.id] = factory.decoder_for(record.message_encoding,
                                                              schemas[record.schema_id])
                elif kind == 'Message':
                    out.append((channels[record.channel_id],
                                decoders[record.channel_id](record.data)))
        except Exception:          # the cut, whichever error mcap raises there
            pass
    return out
