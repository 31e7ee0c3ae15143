"""Live replay: a bag's recorded samples sent to a running controller_node over DDS.

:func:`live_replay` publishes the bag's ``/suspension/ride_height`` (and
``/suspension/body_motion``) messages, byte for byte, in the bag's order, either as fast as
the controller answers (``pace='answered'``: the next sample leaves when the answer of this
one came, or after ``answer_timeout``) or at their recorded pace (``pace='recorded'``: the
gaps between log times), and collects every ``/suspension/damping_cmd`` the controller
sends. The caller compares them with the recorded commands (``analyze_bag --live``). This
is the test a curve passes before it goes on a vehicle: the node itself, its QoS and its
executor, on recorded data.

Publishers and the command subscription are RELIABLE (depth ``RUN_DEPTH``); start the
controller with ``-p qos:=reliable`` so that none of the samples is dropped.

Before the first sample the controller's /diagnostics are read (:func:`check_fresh`): a
controller that is not active, or has already handled samples up to a stamp at or beyond
the bag's first one (a second replay against the same node: the stamps would run backwards
and the controller answer failsafe_c until it recovers), is refused with how to reset it.
"""

from __future__ import annotations

import time

import rclpy
from rclpy.executors import SingleThreadedExecutor

from damper_control.bag import topics
from damper_control.bag.reader import BagReader
from damper_control.bag.topics import stamp_of
from damper_control.ros import msgs as ros_msgs


class LiveReplayError(ConnectionError):
    """The controller could not be reached or stopped answering: the message says which."""


RESET_HINT = ('reset it first: ros2 lifecycle set /controller_node deactivate, then cleanup, '
              'configure, activate (or restart it)')


def check_fresh(status, stamp_ns, first_ns):
    """Refuse a controller that would not answer the bag as it answered the recording.

    ``status``: the key/values of its ``controller_node: damper control`` diagnostics;
    ``stamp_ns``: that message's header stamp (the last sample it handled); ``first_ns``:
    the bag's first ride_height stamp. Raises :class:`LiveReplayError`.
    """
    state = status.get('lifecycle_state', 'active')
    if state != 'active':
        raise LiveReplayError(f'the controller is {state}, not active: it would not answer; '
                              'activate it (ros2 lifecycle set /controller_node activate)')
    handled = int(status.get('samples_handled', '0') or 0)
    if handled > 0 and stamp_ns >= first_ns:
        raise LiveReplayError(
            f'the controller has already handled {handled} samples, up to the stamp '
            f'{stamp_ns * 1e-9:.3f} s; the bag starts at {first_ns * 1e-9:.3f} s, so its '
            'stamps would run backwards and the controller answer failsafe_c until it '
            f'recovers (a second replay?): {RESET_HINT}')


def _diagnostics(node, executor, timeout):
    """Return ``(values, stamp_ns)`` of the controller's status (None: none within timeout)."""
    from diagnostic_msgs.msg import DiagnosticArray
    got = []

    def take(msg):
        for st in msg.status:
            if st.name.endswith(': damper control'):
                stamp = msg.header.stamp.sec * 1_000_000_000 + msg.header.stamp.nanosec
                got.append(({kv.key: kv.value for kv in st.values}, stamp))
    sub = node.create_subscription(DiagnosticArray, topics.TOPIC_DIAGNOSTICS, take,
                                   ros_msgs.qos_profile('reliable', 10))
    end = time.monotonic() + timeout
    while not got and time.monotonic() < end:
        executor.spin_once(timeout_sec=0.05)
    node.destroy_subscription(sub)
    return got[-1] if got else None


def live_replay(bag, *, pace='answered', answer_timeout=1.0, connect_timeout=20.0,
                progress=None, diagnostics_timeout=2.5):
    """Send a bag's samples to a running controller_node: ``-> (answers, sent, missed)``.

    ``answers``: ``[(stamp_ns, data)]`` every damping_cmd received (serialized CDR);
    ``sent``: ride_height samples published; ``missed``: samples not answered within
    ``answer_timeout`` s (pace 'answered'). Raises :class:`LiveReplayError` when no
    controller subscribes within ``connect_timeout`` s, and when its /diagnostics (waited
    for ``diagnostics_timeout`` s; 1 Hz) show it not fresh (:func:`check_fresh`).
    """
    if pace not in ('answered', 'recorded'):
        raise ValueError(f"pace {pace!r}: expected 'answered' or 'recorded'")
    from sensor_msgs.msg import JointState
    context = rclpy.Context()
    rclpy.init(context=context)
    node = rclpy.create_node('live_replay', context=context, start_parameter_services=False)
    executor = SingleThreadedExecutor(context=context)
    executor.add_node(node)
    answers = []
    try:
        qos = ros_msgs.qos_profile('reliable', depth=topics.RUN_DEPTH)
        pubs = {topics.TOPIC_RIDE_HEIGHT: node.create_publisher(
            JointState, topics.TOPIC_RIDE_HEIGHT, qos), topics.TOPIC_BODY_MOTION:
            node.create_publisher(JointState, topics.TOPIC_BODY_MOTION, qos)}
        node.create_subscription(JointState, topics.TOPIC_DAMPING_CMD,
                                 lambda data: answers.append((stamp_of(data), data)), qos,
                                 raw=True)
        end = time.monotonic() + connect_timeout
        ride = pubs[topics.TOPIC_RIDE_HEIGHT]
        while ride.get_subscription_count() < 1 or node.count_publishers(
                topics.TOPIC_DAMPING_CMD) < 1:
            if time.monotonic() > end:
                raise LiveReplayError(f'no controller_node subscribed to '
                                      f'{topics.TOPIC_RIDE_HEIGHT} within {connect_timeout:g} '
                                      f's (same ROS_DOMAIN_ID? started?)')
            executor.spin_once(timeout_sec=0.05)
        time.sleep(0.5)  # let the reliable readers finish matching both ways
        reader = BagReader(bag)
        first = next(iter(reader.messages([topics.TOPIC_RIDE_HEIGHT])), None)
        diag = _diagnostics(node, executor, diagnostics_timeout)
        if diag is not None and first is not None:
            check_fresh(diag[0], diag[1], stamp_of(first.data))
        sent = missed = 0
        t_wall0 = t_log0 = None
        pending = None  # the stamp of the latest ride sample sent (pace 'answered')

        def wait_answer(stamp):
            end = time.monotonic() + answer_timeout
            while not (answers and answers[-1][0] >= stamp):
                if time.monotonic() > end:
                    return False
                executor.spin_once(timeout_sec=0.01)
            return True
        for msg in reader.messages(tuple(pubs)):
            if pace == 'answered' and pending is not None and \
                    msg.topic == topics.TOPIC_RIDE_HEIGHT:
                # The previous sample's answer first (its body_motion went out after it).
                missed += not wait_answer(pending)
                pending = None
            if pace == 'recorded':
                if t_wall0 is None:
                    t_wall0, t_log0 = time.monotonic(), msg.log_time_ns
                due = t_wall0 + (msg.log_time_ns - t_log0) * 1e-9
                while time.monotonic() < due:
                    executor.spin_once(timeout_sec=max(0.0, min(due - time.monotonic(), 0.01)))
            pubs[msg.topic].publish(msg.data)
            if msg.topic != topics.TOPIC_RIDE_HEIGHT:
                continue
            sent += 1
            pending = stamp_of(msg.data)
            if progress is not None and sent % 1000 == 0:
                progress(sent)
        if pace == 'answered' and pending is not None:
            missed += not wait_answer(pending)
        end = time.monotonic() + min(answer_timeout, 0.5)  # the last answers in flight
        while time.monotonic() < end:
            executor.spin_once(timeout_sec=0.05)
        return answers, sent, missed
    finally:
        executor.shutdown()
        node.destroy_node()
        rclpy.shutdown(context=context)
