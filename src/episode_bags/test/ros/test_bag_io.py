"""episode_bags: what BagWriter writes, read back by rosbags and by mcap + mcap_ros2.

No ROS graph here: the CDR bytes are made by rosbags' own serialiser (an implementation
independent of ours and of rclpy's), so every check below is "another library reads our bag".
Killed writers are simulated by closing the file without a footer and by cutting files short.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import numpy as np
import pytest
import yaml
from episode_bags import BagError, BagWriter, info, msgdefs, read_messages, repair
from episode_bags.commands import bag_info, bag_repair
from episode_bags.msgdefs import (
    DefinitionNotFoundError,
    interface_file,
    message_definition,
    type_hash,
)
from mcap.reader import make_reader
from mcap.stream_reader import StreamReader
from mcap_ros2.decoder import DecoderFactory
from rosbags.highlevel import AnyReader
from rosbags.typesys import Stores, get_typestore

TS = get_typestore(Stores.ROS2_JAZZY)
JOINTS = 'sensor_msgs/msg/JointState'
CLOCK = 'rosgraph_msgs/msg/Clock'
QOS = {'history': 'unknown', 'depth': 0, 'reliability': 'reliable',
       'durability': 'transient_local', 'deadline': {'sec': 9223372036, 'nsec': 854775807},
       'lifespan': {'sec': 9223372036, 'nsec': 854775807}, 'liveliness': 'automatic',
       'liveliness_lease_duration': {'sec': 9223372036, 'nsec': 854775807},
       'avoid_ros_namespace_conventions': False}
T0 = 1_700_000_000_000_000_000
DT = 10_000_000
SEPARATOR = '=' * 80
# What spacegnc's nodes publish, and the graph's own /rosout and /parameter_events.
SPACEGNC_TYPES = [
    'sensor_msgs/msg/JointState', 'nav_msgs/msg/Odometry', 'geometry_msgs/msg/Pose',
    'geometry_msgs/msg/PoseStamped', 'geometry_msgs/msg/Twist', 'geometry_msgs/msg/WrenchStamped',
    'trajectory_msgs/msg/JointTrajectory', 'diagnostic_msgs/msg/DiagnosticArray',
    'rosgraph_msgs/msg/Clock', 'visualization_msgs/msg/MarkerArray', 'std_msgs/msg/Empty',
    'std_msgs/msg/String', 'rcl_interfaces/msg/Log', 'rcl_interfaces/msg/ParameterEvent']


def _time(ns: int):
    return TS.types['builtin_interfaces/msg/Time'](sec=ns // 10**9, nanosec=ns % 10**9)


def joints_cdr(i: int) -> bytes:
    msg = TS.types[JOINTS](
        header=TS.types['std_msgs/msg/Header'](stamp=_time(T0 + i * DT), frame_id='base'),
        name=['j1', 'j2'], position=np.array([float(i), -float(i)]),
        velocity=np.array([0.5 * i, 0.0]), effort=np.array([], dtype=np.float64))
    return bytes(TS.serialize_cdr(msg, JOINTS))


def clock_cdr(i: int) -> bytes:
    return bytes(TS.serialize_cdr(TS.types[CLOCK](clock=_time(T0 + i * DT)), CLOCK))


def write_bag(path: Path, n: int, *, close: bool = True, **options) -> BagWriter:
    """``n`` JointState and ``n`` Clock messages, 10 ms apart."""
    writer = BagWriter(path, **options)
    writer.add_topic('/servicer/joint_states', JOINTS, offered_qos_profiles=[QOS])
    writer.add_topic('/clock', CLOCK)
    for i in range(n):
        writer.write('/servicer/joint_states', joints_cdr(i), T0 + i * DT)
        writer.write('/clock', clock_cdr(i), T0 + i * DT + 1)
    if close:
        writer.close()
    return writer


def test_rosbags_reads_the_bag_checks_its_type_hashes_and_decodes_every_message(tmp_path):
    bag = tmp_path / 'episode'
    write_bag(bag, 50, chunk_size=2048)
    assert sorted(p.name for p in bag.iterdir()) == ['episode_0.mcap', 'metadata.yaml']
    # AnyReader parses the ros2msg schemas and fails on a hash that does not match them.
    with AnyReader([bag]) as reader:
        assert {(c.topic, c.msgtype, c.msgcount) for c in reader.connections} == {
            ('/servicer/joint_states', JOINTS, 50), ('/clock', CLOCK, 50)}
        assert all(c.digest.startswith('RIHS01_') for c in reader.connections)
        seen = {'/servicer/joint_states': [], '/clock': []}
        for connection, stamp, raw in reader.messages():
            seen[connection.topic].append((stamp, reader.deserialize(raw, connection.msgtype)))
    joints = seen['/servicer/joint_states']
    assert [stamp for stamp, _ in joints] == [T0 + i * DT for i in range(50)]
    for i, (_, msg) in enumerate(joints):
        assert msg.name == ['j1', 'j2'] and msg.header.frame_id == 'base'
        np.testing.assert_array_equal(msg.position, [i, -i])
        np.testing.assert_array_equal(msg.velocity, [0.5 * i, 0.0])
    assert [m.clock.sec * 10**9 + m.clock.nanosec for _, m in seen['/clock']] == [
        T0 + i * DT for i in range(50)]


def test_mcap_reads_ros2msg_schemas_cdr_channels_and_zstd_chunks(tmp_path):
    bag = tmp_path / 'b'
    write_bag(bag, 40, chunk_size=1024)
    with (bag / 'b_0.mcap').open('rb') as stream:
        reader = make_reader(stream, validate_crcs=True, decoder_factories=[DecoderFactory()])
        assert reader.get_header().profile == 'ros2'
        summary = reader.get_summary()
        assert {s.name: s.encoding for s in summary.schemas.values()} == {
            JOINTS: 'ros2msg', CLOCK: 'ros2msg'}
        assert {c.message_encoding for c in summary.channels.values()} == {'cdr'}
        assert len(summary.chunk_indexes) > 3
        assert {c.compression for c in summary.chunk_indexes} == {'zstd'}
        channel = next(c for c in summary.channels.values() if c.topic != '/clock')
        assert yaml.safe_load(channel.metadata['offered_qos_profiles']) == [QOS]
        assert channel.metadata['topic_type_hash'] == type_hash(JOINTS)
        positions = [list(d.position) for _, c, _, d in reader.iter_decoded_messages()
                     if c.topic == '/servicer/joint_states']
        assert positions == [[i, -i] for i in range(40)]
        (record,) = [m for m in reader.iter_metadata() if m.name == 'rosbag2']
        assert yaml.safe_load(record.metadata['serialized_metadata'])['message_count'] == 80


def test_metadata_yaml_is_rosbag2_version_9(tmp_path):
    bag = tmp_path / 'b'
    write_bag(bag, 30)
    meta = yaml.safe_load((bag / 'metadata.yaml').read_text())['rosbag2_bagfile_information']
    assert meta['version'] == 9 and meta['storage_identifier'] == 'mcap'
    assert meta['relative_file_paths'] == ['b_0.mcap'] and meta['message_count'] == 60
    assert meta['starting_time']['nanoseconds_since_epoch'] == T0
    assert meta['duration']['nanoseconds'] == 29 * DT + 1
    topics = {t['topic_metadata']['name']: t for t in meta['topics_with_message_count']}
    joints = topics['/servicer/joint_states']
    assert joints['message_count'] == 30
    assert joints['topic_metadata'] == {
        'name': '/servicer/joint_states', 'type': JOINTS, 'serialization_format': 'cdr',
        'offered_qos_profiles': [QOS], 'type_description_hash': type_hash(JOINTS)}
    assert meta['files'][0]['message_count'] == 60


def test_schema_is_the_definition_with_its_dependencies_once_each():
    text = message_definition(JOINTS)
    own, *dependencies = text.split(f'\n{SEPARATOR}\n')
    assert own.rstrip().endswith('float64[] effort') and 'std_msgs/Header header' in own
    assert [d.splitlines()[0] for d in dependencies] == [
        'MSG: std_msgs/Header', 'MSG: builtin_interfaces/Time']
    odometry = message_definition('nav_msgs/msg/Odometry')
    names = [line for line in odometry.splitlines() if line.startswith('MSG: ')]
    assert len(names) == len(set(names)) == 9 and 'MSG: geometry_msgs/Vector3' in names
    assert type_hash('no_such_msgs/msg/Nothing') == ''
    with pytest.raises(DefinitionNotFoundError, match='no_such_msgs is not installed'):
        message_definition('no_such_msgs/msg/Nothing')


@pytest.mark.parametrize('type_name', SPACEGNC_TYPES)
def test_rosbags_store_agrees_with_the_installed_interfaces(monkeypatch, type_name):
    """rosbags' Jazzy store gives what rosbags parses from the installed .msg files (the
    fallback for a type the store lacks), and the RIHS01 hash of rosidl's type description."""
    text, rihs01 = message_definition(type_name), type_hash(type_name)
    empty = get_typestore(Stores.EMPTY)
    monkeypatch.setattr(msgdefs, 'store', lambda: empty)
    assert message_definition(type_name) == text and type_hash(type_name) == rihs01
    described = json.loads(interface_file(type_name, '.json').read_text())['type_hashes']
    assert rihs01 == next(h['hash_string'] for h in described if h['type_name'] == type_name)


@pytest.mark.parametrize('compression', ['lz4', 'none'])
def test_other_compressions_read_back(tmp_path, compression):
    bag = tmp_path / 'b'
    write_bag(bag, 20, chunk_size=512, compression=compression)
    with (bag / 'b_0.mcap').open('rb') as stream:
        chunks = make_reader(stream).get_summary().chunk_indexes
    assert {c.compression for c in chunks} == {'' if compression == 'none' else compression}
    assert [m.data for m in read_messages(bag, ['/clock'])] == [clock_cdr(i) for i in range(20)]


def test_killed_writer_leaves_every_complete_chunk_readable(tmp_path):
    bag = tmp_path / 'b'
    writer = write_bag(bag, 200, close=False, chunk_size=2048)
    writer.abort()          # what SIGKILL leaves: no last chunk, no summary, no footer
    summary = info(bag)
    assert not summary.complete and 'no footer' in summary.problem
    recovered = summary.topic('/servicer/joint_states').count
    assert 100 < recovered < 200
    # metadata.yaml was rewritten after each chunk reached the disk: it counts exactly them.
    meta = yaml.safe_load((bag / 'metadata.yaml').read_text())['rosbag2_bagfile_information']
    assert meta['message_count'] == summary.message_count
    # Our reader: the prefix, in order, bytes untouched.
    joints = [m for m in read_messages(bag) if m.topic == '/servicer/joint_states']
    assert [m.data for m in joints] == [joints_cdr(i) for i in range(recovered)]
    # mcap's own stream reader reads the same complete chunks, then hits the cut.
    decoded = _mcap_decode_until_damage(bag / 'b_0.mcap')
    assert [p for topic, p in decoded if topic == '/servicer/joint_states'] == [
        [i, -i] for i in range(recovered)]


def test_a_file_cut_anywhere_reads_up_to_its_last_complete_chunk(tmp_path):
    bag = tmp_path / 'b'
    write_bag(bag, 100, chunk_size=1024)
    data = (bag / 'b_0.mcap').read_bytes()
    counts = []
    for fraction in (0.1, 0.35, 0.6, 0.85, 0.97):
        cut = tmp_path / f'cut{fraction}.mcap'
        cut.write_bytes(data[:int(len(data) * fraction)])
        summary = info(cut)
        assert not summary.complete
        clocks = [m.data for m in read_messages(cut, ['/clock'])]
        assert clocks == [clock_cdr(i) for i in range(len(clocks))]
        counts.append(summary.message_count)
    assert counts == sorted(counts) and counts[0] < counts[-1] <= 200


def test_repair_gives_a_complete_bag_that_rosbags_reads(tmp_path):
    bag = tmp_path / 'b'
    write_bag(bag, 150, close=False, chunk_size=2048).abort()
    recovered = info(bag).message_count
    (bag / 'metadata.yaml').unlink()          # even without it
    repaired = repair(bag)
    assert repaired.complete and repaired.message_count == recovered
    assert (bag / 'b_0.mcap.orig').is_file()
    with AnyReader([bag]) as reader:
        assert sum(c.msgcount for c in reader.connections) == recovered
        positions = [list(reader.deserialize(raw, c.msgtype).position)
                     for c, _, raw in reader.messages() if c.msgtype == JOINTS]
    assert positions == [[i, -i] for i in range(len(positions))]
    assert repair(bag) == info(bag)            # complete: left alone


def _damage_middle_chunk(bag: Path) -> int:
    """Flip 30 bytes of a closed bag's middle chunk (its footer and summary stay intact);
    returns the number of chunks."""
    file = bag / 'b_0.mcap'
    with file.open('rb') as stream:
        summary = make_reader(stream).get_summary()
    chunks = sorted(summary.chunk_indexes, key=lambda c: c.chunk_start_offset)
    middle = chunks[len(chunks) // 2]
    data = bytearray(file.read_bytes())
    for i in range(middle.chunk_start_offset + 60, middle.chunk_start_offset + 90):
        data[i] ^= 0xFF
    file.write_bytes(bytes(data))
    return len(chunks)


def test_a_closed_bag_with_a_damaged_chunk_in_the_middle_is_not_complete(tmp_path, capsys):
    """The footer and summary are intact, so the summary alone says 'complete': info checks
    every chunk, names the damaged one, counts the intact ones; the reader and repair skip it."""
    bag = tmp_path / 'b'
    write_bag(bag, 200, chunk_size=2048)
    chunks = _damage_middle_chunk(bag)
    assert chunks >= 5
    summary = info(bag)
    assert not summary.complete
    assert 'is damaged' in summary.problem
    assert f'{chunks - 1} of {chunks} chunks intact' in summary.problem
    assert 200 < summary.message_count < 400
    assert bag_info(argparse.Namespace(bag=str(bag))) == 0
    assert 'State:       INCOMPLETE' in capsys.readouterr().out
    clocks = [m.data for m in read_messages(bag, ['/clock'])]
    assert len(clocks) == summary.topic('/clock').count
    assert clocks == [c for c in map(clock_cdr, range(200)) if c in set(clocks)]  # in order
    assert clocks[0] == clock_cdr(0) and clocks[-1] == clock_cdr(199)        # both sides kept
    assert bag_repair(argparse.Namespace(bag=str(bag))) == 0
    out = capsys.readouterr().out
    assert out.startswith(f'repaired {bag}: {summary.message_count} messages')
    assert 'State:       complete' in out
    repaired = info(bag)
    assert repaired.complete and repaired.message_count == summary.message_count
    assert (bag / 'b_0.mcap.orig').is_file()
    with AnyReader([bag]) as reader:
        assert sum(c.msgcount for c in reader.connections) == summary.message_count
    assert bag_repair(argparse.Namespace(bag=str(bag))) == 0
    assert capsys.readouterr().out.strip() == f'{bag}: complete, nothing to repair'


def test_bag_repair_of_a_killed_recording_and_its_refusals(tmp_path, capsys):
    bag = tmp_path / 'b'
    write_bag(bag, 150, close=False, chunk_size=2048).abort()
    recovered = info(bag).message_count
    assert bag_repair(argparse.Namespace(bag=str(bag))) == 0
    assert info(bag).complete and info(bag).message_count == recovered
    with pytest.raises(BagError, match='no such bag'):
        bag_repair(argparse.Namespace(bag=str(tmp_path / 'absent')))


def test_bad_bags_raise_one_clear_error_naming_the_path(tmp_path):
    missing = tmp_path / 'nonexistent'
    with pytest.raises(BagError, match=f'{missing}: no such bag'):
        info(missing)
    empty = tmp_path / 'empty.mcap'
    empty.write_bytes(b'')
    with pytest.raises(BagError, match='empty file'):
        info(empty)
    garbage = tmp_path / 'garbage' / 'garbage_0.mcap'
    garbage.parent.mkdir()
    garbage.write_bytes(b'not a bag at all' * 100)
    with pytest.raises(BagError, match='not an MCAP file'):
        info(garbage.parent)
    headless = tmp_path / 'headless.mcap'
    headless.write_bytes(b'\x89MCAP0\r\n\x01\x10')
    with pytest.raises(BagError, match='not a readable MCAP file'):
        info(headless)
    (tmp_path / 'no_bag').mkdir()
    with pytest.raises(BagError, match='no .mcap file'):
        info(tmp_path / 'no_bag')
    # spacegnc bag info prints it as its one line 'spacegnc: error: ...' and exits 2
    with pytest.raises(BagError) as raised:
        bag_info(argparse.Namespace(bag=str(garbage.parent)))
    assert '\n' not in str(raised.value) and str(garbage) in str(raised.value)


def test_bag_info_prints_topics_types_counts_and_duration(tmp_path, capsys):
    bag = tmp_path / 'b'
    write_bag(bag, 25)
    assert bag_info(argparse.Namespace(bag=str(bag))) == 0
    out = capsys.readouterr().out
    assert 'complete' in out and 'Duration:    0.240 s' in out and 'Messages:    50' in out
    assert any(line.split() == ['/clock', CLOCK, '25', 'msgs'] for line in out.splitlines())


def test_a_bag_is_never_overwritten(tmp_path):
    bag = tmp_path / 'b'
    write_bag(bag, 1)
    with pytest.raises(BagError, match='already exists'):
        BagWriter(bag)
    with pytest.raises(BagError, match='compression'):
        BagWriter(tmp_path / 'c', compression='gzip')


def _mcap_decode_until_damage(file: Path) -> list[tuple[str, list[float]]]:
    """(topic, JointState positions or []) of each message mcap reads before the cut."""
    decoders, channels, schemas, out = {}, {}, {}, []
    factory = DecoderFactory()
    with file.open('rb') as stream:
        try:
            for record in StreamReader(stream, validate_crcs=True).records:
                kind = type(record).__name__
                if kind == 'Schema':
                    schemas[record.id] = record
                elif kind == 'Channel':
                    channels[record.id] = record
                    decoders[record.id] = factory.decoder_for(
                        record.message_encoding, schemas[record.schema_id])
                elif kind == 'Message':
                    msg = decoders[record.channel_id](record.data)
                    out.append((channels[record.channel_id].topic,
                                list(getattr(msg, 'position', []))))
        except Exception as exc:  # the cut: whichever error mcap raises there
            assert out, f'nothing read before {exc!r}'
    return out

