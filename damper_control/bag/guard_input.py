"""Serialized controller input and output (CDR bytes) to and from a SampleGuard (ROS-free).

What controller_node does with a message's bytes before the guard decides, and with the
guard's commands after: :class:`GuardInput` holds the fixed layouts of one damper set
(:class:`~damper_control.bag.cdr.JointLayout`) and hands a ``/suspension/ride_height`` or
``/suspension/body_motion`` message to the
:class:`~damper_control.core.guard.SampleGuard`: the fixed layout first (one struct call),
then positions only, then the general decoder (names in any order); an undecodable message
is a counted fault (``undecodable``, ``body.undecodable``) with the stamp when it can be
read. :meth:`GuardInput.encode` serializes a command (``damping_cmd``, ``damper_current``).
"""

import struct

import numpy as np

from damper_control.bag.cdr import decode_joint_state, JointLayout
from damper_control.bag.topics import stamp_of


def readable_stamp(data):
    """Return the stamp (ns) of a message too broken to decode (None without 12 bytes)."""
    try:
        return stamp_of(data)
    except (TypeError, ValueError, struct.error):
        return None


class GuardInput:
    """The layouts of a guard's dampers and the decode order (module docstring)."""

    def __init__(self, guard):
        self.guard = guard
        names = guard.law.dampers
        m = len(names)
        self.ride_pv = JointLayout(names, m, m, 0)
        self.ride_p = JointLayout(names, m, 0, 0)
        self.cmd = JointLayout(names, 0, 0, m)
        self.body_layout = JointLayout(guard.body_names, 0, 2 * m, 2 * m)

    def encode(self, stamp, values):
        """Serialize one command message: ``values`` (m,) as effort, stamped ``stamp`` ns."""
        return self.cmd.encode(stamp, (), (), values)

    def ride(self, data, rx):
        """Hand one ride_height message to the guard; ``rx()`` gives the receive time (ns)."""
        g = self.guard
        r = self.ride_pv.unpack(data)
        if r is not None:
            g.ride_fixed(r[0], None, None, rx(), values=r[1])
            return
        r = self.ride_p.unpack(data)
        if r is not None:
            g.ride(r[0], r[1], None, rx())
            return
        try:
            msg = decode_joint_state(data)
        except (ValueError, TypeError) as exc:
            g.reject('undecodable', str(exc), readable_stamp(data))
            return
        g.ride(msg.stamp_ns, msg.position, msg.velocity, rx(), names=msg.names,
               n_effort=msg.effort.size)

    def body(self, data):
        """Hand one body_motion message to the guard."""
        g = self.guard
        r = self.body_layout.unpack(data)
        m2 = 2 * g.m
        if r is not None:
            g.body(r[0], None, r[1][:m2], r[1][m2:])
            return
        try:
            msg = decode_joint_state(data)
        except (ValueError, TypeError) as exc:
            g._fault('body.undecodable', f'body_motion: {exc}')
            return
        g.body(msg.stamp_ns, msg.names, msg.velocity, msg.effort, msg.position.size)

    def failsafe(self):
        """Return the failsafe command ``(m,)`` of a guard that cannot answer itself.

        With a valve the guard's currents are set to the failsafe current too.
        """
        g = self.guard
        out = np.full(len(self.cmd.names), g.config.failsafe_c)
        if g.valve is not None:
            g.current.fill(g.valve.failsafe_current)
        return out

    def warm_up(self):
        """Run the codecs once (their first call allocates and caches)."""
        g = self.guard
        self.cmd.encode(0, (), (), g.out)
        self.ride_pv.unpack(self.ride_pv.encode(0, g.v, g.v))
