"""recorder_node: records every topic of a run into a rosbag2 MCAP bag.

Subscribes with ``raw=True`` (no deserialization) to the run topics of
:data:`damper_control.ros.msgs.RUN_TOPICS` and writes the serialized bytes through
:class:`damper_control.bag.BagWriter`, the same format as ``--transport inproc``. The log
time of each message is its header stamp (simulation time; Clock: its clock field), so a
run gives the same bag times on every replay, and messages are written in (stamp, topic)
order: a small reorder buffer holds each message until every high-rate topic has passed its
stamp (/diagnostics does not hold the others back). A /diagnostics message that arrives after
the streams have been written past its stamp is logged at the time already written (its
header keeps the stamp; counted as ``retimed``), so the bag stays in log-time order.

Subscriptions are RELIABLE with a deep KEEP_LAST history (``qos_depth``), so that a burst
does not overwrite unread samples. On SIGINT or SIGTERM it stops listening for new work,
drains what DDS already delivered (until ``drain_idle`` s pass without a message, at most
``drain_max`` s), writes the rest of the buffer and closes the bag (summary, footer,
metadata.yaml). Status lines (JSON) on stdout: ``ready``, ``done`` (counts per topic).

Killed (SIGKILL, a crash, power kept): every ``flush_period`` s (steady clock, default
0.05) the open MCAP chunk is closed and handed to the OS, so a killed recorder loses at most
the last flush_period of messages (plus the few held for ordering); ``analyze_bag`` reads
such a bag and ``analyze_bag DIR --recover OUT`` rewrites it whole.

Counts of the run in metadata.yaml ``custom_data`` (on close): the plant's and the
controller's latest /diagnostics values, ``plant.<key>`` for samples, n_samples, state,
commands, timeouts (lockstep answers not in time), late (realtime commands that were not
the answer of the previous sample when the plant stepped), missed (samples never answered),
overruns, bad_commands; ``controller.<key>`` for samples_handled, samples_rejected,
failsafe_commands, failsafe_entries; and ``recorder.unanswered_samples`` (ride_height
samples without a damping_cmd of the same stamp in the bag), ``recorder.messages``.
"""

import heapq
import sys
import time

import rclpy
from rclpy.clock import Clock, ClockType
from rclpy.node import Node

from damper_control.bag import BagWriter
from damper_control.ros import msgs as ros_msgs, node_main
from damper_control.ros.node_main import descriptor

NODE_NAME = 'recorder_node'
DEFAULT_EXECUTOR = 'events'
# Topics that hold back the reorder buffer (one message per sample each).
# The valve currents of a damper map (recorded when asked for) come right after damping_cmd.
_ALL = ros_msgs.RUN_TOPICS + (ros_msgs.CURRENT_TOPIC,)
_STREAMS = frozenset(t for t, _ in _ALL if t != ros_msgs.TOPIC_DIAGNOSTICS)
_TYPES = dict(_ALL)
_RANK = {t: i for i, (t, _) in enumerate(ros_msgs.RUN_TOPICS)}
_RANK[ros_msgs.TOPIC_DAMPER_CURRENT] = _RANK[ros_msgs.TOPIC_DAMPING_CMD] + 0.5
# The /diagnostics values the recorder keeps in custom_data, by status name suffix.
_DIAG_KEYS = {
    ': plant': ('plant', ('samples', 'n_samples', 'state', 'commands', 'timeouts', 'late',
                          'missed', 'overruns', 'bad_commands')),
    ': damper control': ('controller', ('samples_handled', 'samples_rejected',
                                        'failsafe_commands', 'failsafe_entries')),
}


def _msg_class(msg_type):
    import importlib
    pkg, _, name = msg_type.split('/')
    return getattr(importlib.import_module(f'{pkg}.msg'), name)


class RecorderNode(Node):
    """Writes the run topics to ``bag``; call :meth:`close` to finalize."""

    _check_undeclared_parameters = node_main.check_undeclared  # names them

    def __init__(self, **kwargs):
        super().__init__(NODE_NAME, **kwargs)
        bag = self.declare_parameter('bag', '', descriptor(
            'bag directory to write (must not exist or be empty unless overwrite)',
            read_only=True)).value
        overwrite = self.declare_parameter('overwrite', False, descriptor(
            'replace an existing bag in that directory', read_only=True)).value
        topics = self.declare_parameter('topics', [t for t, _ in ros_msgs.RUN_TOPICS],
                                        descriptor('topics to record', read_only=True)).value
        depth = self.declare_parameter('qos_depth', ros_msgs.RECORDER_DEPTH, descriptor(
            'history depth of the reliable subscriptions', read_only=True)).value
        custom = self.declare_parameter('custom_data', [''], descriptor(
            'key=value strings stored in metadata.yaml custom_data', read_only=True)).value
        self.max_buffer = self.declare_parameter('max_buffer', 100000, descriptor(
            'reorder buffer bound (messages); beyond it the oldest is written',
            read_only=True)).value
        flush_period = self.declare_parameter('flush_period', 0.05, descriptor(
            'seconds (steady clock) between chunk flushes to the OS: what a killed recorder '
            'can lose; 0: only on close', read_only=True)).value
        if not (isinstance(flush_period, (int, float)) and 0 <= flush_period <= 3600):
            raise ValueError(f'flush_period: expected 0..3600 s, got {flush_period!r}')
        if not bag:
            bag = time.strftime('runs/bag_%Y%m%d_%H%M%S', time.gmtime())
        unknown = [t for t in topics if t not in _TYPES]
        if unknown:
            raise ValueError(f'topics: {unknown} are not run topics ({sorted(_TYPES)})')
        custom_data = {}
        for item in custom:
            if item:
                key, sep, val = item.partition('=')
                if not sep or not key:
                    raise ValueError(f'custom_data: {item!r} is not key=value')
                custom_data[key] = val
        self.writer = BagWriter(bag, overwrite=overwrite, custom_data=custom_data or None)
        self.path = str(self.writer.path)
        qos = ros_msgs.qos_profile('reliable', depth)
        self.counts = {t: 0 for t in topics}
        # Every recorded stream must pass a stamp before it is written: deterministic order.
        self._last = {t: -1 for t in topics if t in _STREAMS}
        self._heap = []
        self._seq = 0
        self.out_of_order = 0
        self.retimed = 0
        self.forced = 0
        self._flushed = -1
        self.last_rx = time.monotonic()
        self.flushes = 0
        self._written_at_flush = 0
        self.diag_values = {}  # 'plant.late' -> '3', ... (latest /diagnostics of each node)
        self.unanswered = 0
        self._open_sample = None  # stamp of the last ride_height written, until answered
        self._pair = (ros_msgs.TOPIC_RIDE_HEIGHT in topics
                      and ros_msgs.TOPIC_DAMPING_CMD in topics)
        for t in topics:
            offered = ros_msgs.bag_qos('reliable', ros_msgs.DIAGNOSTICS_DEPTH
                                       if t == ros_msgs.TOPIC_DIAGNOSTICS
                                       else ros_msgs.DEFAULT_DEPTH)
            self.writer.add_topic(t, _TYPES[t], offered)
            self.create_subscription(_msg_class(_TYPES[t]), t, self._callback(t), qos,
                                     raw=True)
        self._flush_timer = None
        if flush_period > 0:
            self._flush_timer = self.create_timer(
                float(flush_period), self.flush, clock=Clock(clock_type=ClockType.STEADY_TIME))
        self.get_logger().info(f'recording {len(topics)} topics to {self.path}')
        ros_msgs.emit('ready', node=NODE_NAME, bag=self.path)

    def _callback(self, topic):
        rank = _RANK[topic]
        stream = topic in _STREAMS
        counts = self.counts
        last = self._last

        diagnostics = topic == ros_msgs.TOPIC_DIAGNOSTICS

        def on_message(data):
            stamp = ros_msgs.stamp_of(data)
            counts[topic] += 1
            if diagnostics:
                self._note_diagnostics(data)
            if stamp < self._flushed:
                if not stream:
                    # A late /diagnostics (its publisher's clock lags the streams): log it
                    # at the time already written, so the bag stays in log-time order.
                    self.retimed += 1
                    self._write(topic, self._flushed, data)
                    return
                # A stream older than what is already written: kept at its stamp, counted.
                self.out_of_order += 1
                self._write(topic, stamp, data)
                return
            self._seq += 1
            heapq.heappush(self._heap, (stamp, rank, self._seq, topic, data))
            if stream:
                last[topic] = stamp
            self._flush()
        return on_message

    def _flush(self):
        heap = self._heap
        if not heap:
            return
        mark = min(self._last.values(), default=1 << 62)
        while heap and (heap[0][0] <= mark or len(heap) > self.max_buffer):
            if heap[0][0] > mark:
                self.forced += 1
            stamp, _, _, topic, data = heapq.heappop(heap)
            self._write(topic, stamp, data)
            self._flushed = stamp

    def _write(self, topic, stamp, data):
        """Write one message in stamp order; pair samples with their answers."""
        self.writer.write(topic, max(stamp, 0), data)
        if self._pair:
            if topic == ros_msgs.TOPIC_RIDE_HEIGHT:
                if self._open_sample is not None:
                    self.unanswered += 1
                self._open_sample = stamp
            elif topic == ros_msgs.TOPIC_DAMPING_CMD and stamp == self._open_sample:
                self._open_sample = None

    def flush(self):
        """Hand every message written so far to the OS (a new MCAP chunk starts)."""
        n = self.writer.message_count
        if n != self._written_at_flush and not self.writer.closed:
            self.writer.flush()
            self._written_at_flush = n
            self.flushes += 1

    def _note_diagnostics(self, data):
        try:
            from diagnostic_msgs.msg import DiagnosticArray
            from rclpy.serialization import deserialize_message
            msg = deserialize_message(bytes(data), DiagnosticArray)
        except Exception:  # a foreign or broken message: recorded as it is, not read
            return
        for status in msg.status:
            for suffix, (prefix, keys) in _DIAG_KEYS.items():
                if status.name.endswith(suffix):
                    values = {kv.key: kv.value for kv in status.values}
                    for k in keys:
                        if k in values:
                            self.diag_values[f'{prefix}.{k}'] = str(values[k])

    def run_counts(self):
        """Return the counts stored in custom_data on close (str -> str)."""
        out = dict(self.diag_values)
        if self._pair:
            out['recorder.unanswered_samples'] = str(
                self.unanswered + (self._open_sample is not None))
        out['recorder.messages'] = str(self.writer.message_count)
        out['recorder.out_of_order'] = str(self.out_of_order)
        out['recorder.retimed'] = str(self.retimed)
        return out

    def close(self):
        """Write what is buffered and finalize the bag; returns the summary dict."""
        while self._heap:
            stamp, _, _, topic, data = heapq.heappop(self._heap)
            self._write(topic, stamp, data)
        counts = self.run_counts()
        self.writer.update_custom_data(counts)  # these counts exist only now
        self.writer.close()
        return {'node': NODE_NAME, 'bag': self.path, 'counts': dict(self.counts),
                'messages': self.writer.message_count, 'out_of_order': self.out_of_order,
                'retimed': self.retimed,
                'forced_by_buffer': self.forced, 'flushes': self.flushes, 'run': counts,
                'cpu_time': time.process_time()}


def spin_and_drain(node, executor, stop, drain_idle=0.3, drain_max=5.0):
    """Spin until a stop is requested, then until DDS has nothing more for us."""
    while rclpy.ok() and not stop.is_set():
        executor.spin_once(timeout_sec=0.1)
    end = time.monotonic() + drain_max
    before = sum(node.counts.values())
    idle_since = time.monotonic()
    while rclpy.ok() and time.monotonic() < end:
        executor.spin_once(timeout_sec=0.02)
        now_count = sum(node.counts.values())
        if now_count != before:
            before = now_count
            idle_since = time.monotonic()
        elif time.monotonic() - idle_since >= drain_idle:
            break


def _close(node):
    ros_msgs.emit('done', **node.close())


def main(args=None):
    """Console script ``recorder_node``: ``[--executor single|events] --ros-args -p bag:=DIR``."""
    return node_main.run_node(args, name=NODE_NAME, description='damper_control bag recorder',
                              make_node=lambda _executor: RecorderNode(), body=spin_and_drain,
                              default_executor=DEFAULT_EXECUTOR, close=_close)


if __name__ == '__main__':
    sys.exit(main())
