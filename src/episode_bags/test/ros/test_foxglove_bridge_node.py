"""foxglove_bridge in process, read by a WebSocket client of the Foxglove protocol written here
(the app's side: handshake, ``advertise``, ``subscribe``, binary message data): a topic of the
graph is advertised with its ros2msg schema and its messages arrive as their CDR bytes."""

import base64
import json
import os
import socket
import struct
import time

import pytest
import rclpy
from episode_bags.foxglove_bridge_node import FoxgloveBridgeNode
from episode_bags.msgdefs import message_definition
from rclpy.executors import SingleThreadedExecutor
from rclpy.parameter import Parameter
from rclpy.serialization import deserialize_message
from sensor_msgs.msg import JointState
from spacegnc_util.ros import topics as T
from spacegnc_util.ros.conversions import joint_state_msg

SUBPROTOCOL = 'foxglove.sdk.v1'


class Client:
    """The least of a Foxglove WebSocket client: text (JSON) and binary frames."""

    def __init__(self, port: int, spin) -> None:
        self._spin = spin
        self._sock = socket.create_connection(('127.0.0.1', port), timeout=5)
        key = base64.b64encode(os.urandom(16)).decode()
        self._sock.sendall((
            f'GET / HTTP/1.1\r\nHost: 127.0.0.1:{port}\r\nUpgrade: websocket\r\n'
            f'Connection: Upgrade\r\nSec-WebSocket-Key: {key}\r\n'
            f'Sec-WebSocket-Version: 13\r\nSec-WebSocket-Protocol: {SUBPROTOCOL}\r\n\r\n'
        ).encode())
        self._buffer = b''
        while b'\r\n\r\n' not in self._buffer:
            self._buffer += self._sock.recv(4096)
        head, self._buffer = self._buffer.split(b'\r\n\r\n', 1)
        assert head.startswith(b'HTTP/1.1 101'), head
        self._sock.setblocking(False)

    def _read(self, n: int, deadline: float) -> bytes:
        while len(self._buffer) < n:
            assert time.monotonic() < deadline, 'no frame from the bridge'
            self._spin()
            try:
                self._buffer += self._sock.recv(65536)
            except BlockingIOError:
                pass
        out, self._buffer = self._buffer[:n], self._buffer[n:]
        return out

    def frame(self, timeout: float = 10.0) -> tuple[int, bytes]:
        """The next data frame: (opcode, payload); the server's frames are not masked."""
        deadline = time.monotonic() + timeout
        first, second = self._read(2, deadline)
        size = second & 0x7F
        if size == 126:
            (size,) = struct.unpack('>H', self._read(2, deadline))
        elif size == 127:
            (size,) = struct.unpack('>Q', self._read(8, deadline))
        return first & 0x0F, self._read(size, deadline)

    def send(self, message: dict) -> None:
        payload, mask = json.dumps(message).encode(), os.urandom(4)
        header = bytes([0x81, 0x80 | len(payload)]) if len(payload) < 126 else \
            bytes([0x81, 0x80 | 126]) + struct.pack('>H', len(payload))
        masked = bytes(b ^ mask[i % 4] for i, b in enumerate(payload))
        self._sock.setblocking(True)
        self._sock.sendall(header + mask + masked)
        self._sock.setblocking(False)

    def json_until(self, op: str) -> dict:
        while True:
            opcode, payload = self.frame()
            if opcode == 1 and json.loads(payload).get('op') == op:
                return json.loads(payload)


@pytest.fixture
def bridge():
    os.environ['ROS_AUTOMATIC_DISCOVERY_RANGE'] = 'LOCALHOST'
    rclpy.init(domain_id=210 + os.getpid() % 20)
    probe = rclpy.create_node('plant_sim')
    states = T.publisher(probe, T.JOINT_STATES)
    node = FoxgloveBridgeNode(parameter_overrides=[Parameter('port', value=0)])
    executor = SingleThreadedExecutor()
    executor.add_node(node)
    executor.add_node(probe)
    yield node, probe, states, lambda: executor.spin_once(timeout_sec=0.02)
    executor.shutdown()
    node.destroy_node()
    probe.destroy_node()
    rclpy.try_shutdown()


def test_a_topic_is_advertised_with_its_schema_and_its_messages_are_the_cdr_bytes(bridge):
    node, probe, states, spin = bridge
    msg = joint_state_msg(30_000_000, ['joint1', 'joint2'], [0.1, -0.2], [0.0, 0.5])
    states.publish(msg)
    client = Client(node._writer.port, spin)
    topic = T.JOINT_STATES.resolved()
    channel = None
    while channel is None:
        advertised = client.json_until('advertise')
        channel = next((c for c in advertised['channels'] if c['topic'] == topic), None)
    assert (channel['encoding'], channel['schemaName'], channel['schemaEncoding']) == (
        'cdr', 'sensor_msgs/msg/JointState', 'ros2msg')
    assert channel['schema'] == message_definition('sensor_msgs/msg/JointState')
    client.send({'op': 'subscribe', 'subscriptions': [{'id': 7, 'channelId': channel['id']}]})
    # Sent until a frame comes: the server takes the subscription in a thread of its own, and
    # a message logged before it has none goes nowhere (flaked under load).
    probe.create_timer(0.1, lambda: states.publish(msg))
    while True:
        opcode, payload = client.frame()
        if opcode == 2 and payload[0] == 0x01:      # binary: message data
            break
    subscription, _log_time = struct.unpack_from('<IQ', payload, 1)
    assert subscription == 7
    # The bytes the subscription took, untouched (rmw's; their trailing padding may differ
    # from what serialize_message writes): they decode to the message sent.
    got = deserialize_message(payload[13:], JointState)
    assert (got.header.stamp, got.name, got.position, got.velocity) == (
        msg.header.stamp, msg.name, msg.position, msg.velocity)
    assert node.counts[topic] >= 1
