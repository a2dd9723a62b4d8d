"""Inputs taken only from the publisher the topic contract names (:mod:`.topics`).

Anyone on the DDS domain can publish on any topic, and the pip install has no SROS2 (no DDS
Security plugins, no keystore), so nothing below the application says who sent a message. A
node that takes commands (set-points, efforts) or status therefore checks the sender of each
message itself: the writer's GID, matched against the graph's publishers of the topic
(``get_publishers_info_by_topic``: endpoint GID -> node name and namespace). A message is taken
when its publisher belongs to the node the contract names (:attr:`.Topic.publisher`, or the one
given), in this node's namespace, and no second node of that name was on the graph when the
publisher was first seen; every other one is counted as ``rejected.untrusted`` and never
deserialised, so a flood of them costs little.

rclpy 7.1 does not hand a callback the publisher's GID: the message info it gives a two-argument
callback has the source and reception timestamps and sequence numbers only (rcl's
``rmw_message_info_t`` has ``publisher_gid``; rclpy's take leaves it out). So a trusted
subscription takes its messages itself: its handle is a subclass of rclpy's subscription whose
``take_message`` (what the executor calls) takes through rcl's C API,
``rcl_take_serialized_message`` by ctypes on the librcl rclpy has loaded, which gives the GID
with each message, and deserialises only what it keeps. The executor, the wait set and the
callback are rclpy's as before.

What this is not: node names are not authenticated. A process that names its node as the
expected publisher and is on the graph *before* it is trusted as it; one that joins after is
not (two nodes of one name: the newcomer's publishers are refused). Only DDS Security (SROS2)
authenticates participants; see ``RELIABILITY.md``.
"""

from __future__ import annotations

import ctypes
import threading
import time
from collections.abc import Callable
from typing import Any

from rclpy import _rclpy_pybind11 as _rclpy
from rclpy.event_handler import SubscriptionEventCallbacks
from rclpy.node import Node
from rclpy.serialization import deserialize_message
from rclpy.subscription import Subscription

from .conversions import MessageRejected
from .rejections import Rejections
from .topics import EVERY_NODE, Topic

#: The node name rmw reports for an endpoint whose node it has not heard of yet.
UNKNOWN_NODE = '_NODE_NAME_UNKNOWN_'
#: Wall seconds a topic's first publisher may take to show up on the graph with its node's
#: name (the ROS discovery info can come after the first message).
RESOLVE_WAIT = 2.0
#: Untrusted messages one take drops before it lets the executor serve something else.
DROP_BURST = 1000

_RCL_RET_OK, _RCL_RET_SUBSCRIPTION_TAKE_FAILED = 0, 401


# --- rcl's C API, by ctypes (the structs of rmw/types.h and rcutils, Jazzy) -----------------
class _Allocator(ctypes.Structure):
    _fields_ = [('allocate', ctypes.c_void_p), ('deallocate', ctypes.c_void_p),
                ('reallocate', ctypes.c_void_p), ('zero_allocate', ctypes.c_void_p),
                ('state', ctypes.c_void_p)]


class _SerializedMessage(ctypes.Structure):                 # rcutils_uint8_array_t
    _fields_ = [('buffer', ctypes.POINTER(ctypes.c_uint8)), ('buffer_length', ctypes.c_size_t),
                ('buffer_capacity', ctypes.c_size_t), ('allocator', _Allocator)]


class _Gid(ctypes.Structure):                               # rmw_gid_t
    _fields_ = [('implementation_identifier', ctypes.c_char_p), ('data', ctypes.c_uint8 * 16)]


class _MessageInfo(ctypes.Structure):                       # rmw_message_info_t
    _fields_ = [('source_timestamp', ctypes.c_int64), ('received_timestamp', ctypes.c_int64),
                ('publication_sequence_number', ctypes.c_uint64),
                ('reception_sequence_number', ctypes.c_uint64), ('publisher_gid', _Gid),
                ('from_intra_process', ctypes.c_bool)]


class _Rcl:
    """The three C functions, from the librcl and librcutils that rclpy has loaded."""

    _instance: _Rcl | None = None

    def __init__(self) -> None:
        try:
            rcl, rcutils = ctypes.CDLL('librcl.so'), ctypes.CDLL('librcutils.so')
        except OSError as exc:
            raise RuntimeError(f'trusted inputs: rcl C library not found ({exc})') from None
        self.take = rcl.rcl_take_serialized_message
        self.take.argtypes = [ctypes.c_void_p, ctypes.POINTER(_SerializedMessage),
                              ctypes.POINTER(_MessageInfo), ctypes.c_void_p]
        self.take.restype = ctypes.c_int
        rcutils.rcutils_get_default_allocator.restype = _Allocator
        self.allocator = rcutils.rcutils_get_default_allocator()
        self.init = rcutils.rcutils_uint8_array_init
        self.init.argtypes = [ctypes.POINTER(_SerializedMessage), ctypes.c_size_t,
                              ctypes.POINTER(_Allocator)]
        self.fini = rcutils.rcutils_uint8_array_fini
        self.fini.argtypes = [ctypes.POINTER(_SerializedMessage)]

    @classmethod
    def get(cls) -> _Rcl:
        if cls._instance is None:
            cls._instance = cls()
        return cls._instance


class _GidTakingHandle(_rclpy.Subscription):
    """rclpy's subscription handle whose ``take_message`` sees each message's publisher GID:
    ``admit(gid, data)`` says whether to keep it; the ones it refuses are dropped unparsed."""

    def __init__(self, node_handle: Any, msg_type: type, topic: str, qos: Any,
                 admit: Callable[[bytes, bytes], bool]) -> None:
        super().__init__(node_handle, msg_type, topic, qos)
        self._rcl = rcl = _Rcl.get()
        self._admit = admit
        self._lock = threading.Lock()
        self._buffer = _SerializedMessage()
        self._info = _MessageInfo()
        if rcl.init(ctypes.byref(self._buffer), 1024, ctypes.byref(rcl.allocator)):
            raise RuntimeError('trusted inputs: cannot allocate a message buffer')

    def take_message(self, msg_type: type, raw: bool) -> tuple[Any, dict] | None:
        with self._lock:
            buffer, info = self._buffer, self._info
            if not buffer.buffer:       # released: the subscription is being destroyed
                return None
            for _ in range(DROP_BURST):
                ret = self._rcl.take(self.pointer, ctypes.byref(buffer), ctypes.byref(info),
                                     None)
                if ret == _RCL_RET_SUBSCRIPTION_TAKE_FAILED:
                    return None
                if ret != _RCL_RET_OK:
                    raise RuntimeError(f'rcl_take_serialized_message failed ({ret})')
                data = ctypes.string_at(buffer.buffer, buffer.buffer_length)
                if self._admit(bytes(info.publisher_gid.data), data):
                    break
            else:
                return None             # still more: the wait set wakes the executor again
            details = {'source_timestamp': info.source_timestamp,
                       'received_timestamp': info.received_timestamp,
                       'publication_sequence_number': info.publication_sequence_number,
                       'reception_sequence_number': info.reception_sequence_number,
                       'publisher_gid': bytes(info.publisher_gid.data)}
        return (data if raw else deserialize_message(data, msg_type)), details

    def release_buffer(self) -> None:
        with self._lock:
            if self._buffer.buffer:
                self._rcl.fini(ctypes.byref(self._buffer))

    def destroy_when_not_in_use(self) -> None:
        super().destroy_when_not_in_use()
        self.release_buffer()


class PublisherCheck:
    """Who may publish on one topic to one node: the publishers of node ``expected`` in the
    node's namespace, judged once per publisher GID."""

    def __init__(self, node: Node, topic: str, expected: str, wait: float = RESOLVE_WAIT) -> None:
        self._node = node
        self.topic = topic
        self.expected = expected
        self._namespace = node.get_namespace()
        self._wait = wait
        self._verdicts: dict[bytes, str] = {}         # GID -> '' (trusted) or why not
        self._trusted_any = False

    def why_not(self, gid: bytes) -> str:
        """'' when the publisher ``gid`` is trusted, else why it is not."""
        verdict = self._verdicts.get(gid)
        if verdict is not None:
            return verdict
        endpoint = self._endpoint(gid)
        # The first publisher of a topic may be ahead of its node's discovery info: wait for it
        # (once it is known, another unknown one is refused at once, and judged again later).
        deadline = time.monotonic() + (0.0 if self._trusted_any else self._wait)
        while (endpoint is None or endpoint.node_name == UNKNOWN_NODE) \
                and time.monotonic() < deadline:
            time.sleep(0.01)
            endpoint = self._endpoint(gid)
        if endpoint is None or endpoint.node_name == UNKNOWN_NODE:
            return f'{self.topic}: publisher {gid.hex()} is not on the graph (no node name)'
        name, namespace = endpoint.node_name, endpoint.node_namespace
        if (name, namespace) != (self.expected, self._namespace):
            verdict = (f'{self.topic}: publisher of node {namespace.rstrip("/")}/{name}, '
                       f'not of {self.expected}')
        elif self._claimants() > 1:
            verdict = (f'{self.topic}: a second node named {self.expected} is on the graph; '
                       'its publishers are not trusted')
        else:
            verdict = ''
            self._trusted_any = True
        self._verdicts[gid] = verdict
        return verdict

    def _endpoint(self, gid: bytes) -> Any:
        for endpoint in self._node.get_publishers_info_by_topic(self.topic):
            if bytes(endpoint.endpoint_gid) == gid:
                return endpoint
        return None

    def _claimants(self) -> int:
        return sum(1 for name, namespace in self._node.get_node_names_and_namespaces()
                   if (name, namespace) == (self.expected, self._namespace))


class TrustedInputs:
    """One node's trusted subscriptions; the refused messages are counted on ``rejections``."""

    def __init__(self, node: Node, rejections: Rejections, wait: float = RESOLVE_WAIT) -> None:
        self._node = node
        self._rejections = rejections
        self._wait = wait
        self.checks: dict[str, PublisherCheck] = {}
        self._logged: set[bytes] = set()

    def subscription(self, topic: Topic, callback: Callable[[Any], None], *,
                     publisher: str = '', claims: Callable[[Any], bool] | None = None,
                     raw: bool = False, count: bool = True) -> Subscription:
        """Subscribe ``callback`` to ``topic``, with the messages of ``publisher`` (default:
        the contract's) only.

        :param claims: for a topic every node publishes on (``episode/status``): whether a
            message says it comes from ``publisher``; a refused message that does not is none
            of this node's business and is dropped uncounted (it is then deserialised).
        :param count: False: every refused message is dropped uncounted and unread (a reader
            that wants one node's messages of a topic others publish on too, as a test's).
        """
        expected = publisher or topic.publisher
        if expected == EVERY_NODE:
            raise ValueError(f'{topic.name}: every node publishes it; name the one to trust')
        quiet = SubscriptionEventCallbacks(use_default_callbacks=False)
        sub = self._node.create_subscription(topic.type, topic.name, callback, topic.qos,
                                             event_callbacks=quiet, raw=raw)
        check = PublisherCheck(self._node, sub.topic_name, expected, self._wait)
        self.checks[topic.name] = check

        def admit(gid: bytes, data: bytes) -> bool:
            why = check.why_not(gid)
            if not why:
                return True
            if count and (claims is None or claims(deserialize_message(data, topic.type))):
                self._reject(topic.name, gid, why)
            return False

        # The same subscription with a GID-taking handle in place of rclpy's (its reader has
        # matched nothing yet: nothing is spinning while a node builds its endpoints).
        old = sub.handle
        with self._node.handle:
            new = _GidTakingHandle(self._node.handle, topic.type, topic.name,
                                   topic.qos.get_c_qos_profile(), admit)
        sub._Subscription__subscription = new
        old.destroy_when_not_in_use()
        return sub

    def _reject(self, topic: str, gid: bytes, why: str) -> None:
        if gid not in self._logged and len(self._logged) < 20:   # once per publisher
            self._logged.add(gid)
            self._node.get_logger().warning(f'untrusted publisher: {why}')
        self._rejections.reject(topic, MessageRejected('untrusted', why))
