"""The joints' health (paper 002's failures) <-> ``diagnostic_msgs/DiagnosticArray``.

``plant_sim`` publishes ``servicer/joint_health`` with the state of every tick, stamped with
it: one ``DiagnosticStatus`` per arm joint, base to tip, ``name`` the URDF joint name,
``hardware_id`` ``plant_sim``, level ``OK`` / message ``ok`` for a healthy joint and level
``ERROR`` / message ``locked`` for a failed one. A standard message, so ``rqt_robot_monitor``
and Foxglove's diagnostics panel show it as they are; one a tick, so a lockstep node joins it
at its own ticks by stamp like any state (the message is built once per change and restamped).

Parsing is as strict as :mod:`.conversions`: a status naming a joint the arm lacks, a missing
joint or a level other than OK / ERROR is a :class:`MessageRejected` (``names`` / ``level``),
counted by the node and never handed to a core.
"""

from __future__ import annotations

from collections.abc import Sequence

from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus

from .conversions import MessageRejected, _few, stamp_from_ns

HARDWARE_ID = 'plant_sim'


def joint_health_msg(names: Sequence[str], failed: Sequence[int]) -> DiagnosticArray:
    """The health of joints ``names`` with ``failed`` (1-based) locked; stamp it per tick."""
    msg = DiagnosticArray()
    locked = set(failed)
    msg.status = [
        DiagnosticStatus(level=DiagnosticStatus.ERROR if i in locked else DiagnosticStatus.OK,
                         name=name, message='locked' if i in locked else 'ok',
                         hardware_id=HARDWARE_ID)
        for i, name in enumerate(names, start=1)]
    return msg


def stamped(msg: DiagnosticArray, ns: int) -> DiagnosticArray:
    """``msg`` with the stamp of tick ``ns`` (in place: the same health, tick after tick)."""
    msg.header.stamp = stamp_from_ns(ns)
    return msg


def failed_joints(msg: DiagnosticArray, names: Sequence[str],
                  field: str = 'joint_health') -> tuple[int, ...]:
    """The locked joints (1-based, base to tip) a health message reports."""
    by_name = {status.name: status for status in msg.status}
    unknown = sorted(set(by_name) - set(names))
    missing = sorted(set(names) - set(by_name))
    if unknown or missing or len(msg.status) != len(names):
        raise MessageRejected('names', f'{field}: {len(msg.status)} statuses, unknown joints '
                              f'{_few(unknown)}, missing {_few(missing)}')
    failed = []
    for i, name in enumerate(names, start=1):
        level = by_name[name].level
        if level not in (DiagnosticStatus.OK, DiagnosticStatus.ERROR):
            raise MessageRejected('level', f'{field}: {name}: level {level!r} is neither OK '
                                  'nor ERROR')
        if level == DiagnosticStatus.ERROR:
            failed.append(i)
    return tuple(failed)
