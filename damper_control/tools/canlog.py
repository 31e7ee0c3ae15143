"""A car's CAN log to a bag of the package's topics, and a bag back to a CAN log.

:func:`log_to_bag` reads a log with python-can's readers (candump ``.log``, Vector ``.asc``
and ``.blf``, ``.csv``, ``.trc``, ASAM ``.mf4`` where asammdf is installed), decodes it
with a DBC and signal map (:mod:`damper_control.can.contract`) the way the bridge node
does (:class:`~damper_control.can.bridge.ControllerLink`) and writes a rosbag2 MCAP bag:

- ``/suspension/ride_height`` (a sample per frame that closes one; a refused or missing
  corner is NaN, as the controller would have seen it), ``/suspension/body_accel`` where
  the map has body accelerations, ``/clock``;
- ``/suspension/damping_cmd`` and ``/suspension/damper_current`` from the setpoint frames
  (the coefficients and currents the controller sent), stamped with the sample they answer;
- ``/can/frames``: every frame as one candump line (``(t) can0 ID#DATA`` or
  ``ID##<flags>DATA`` for CAN FD), a frame refused by its checks marked
  ``; refused=<cause>``.

A log cut short (a truncated file, an unreadable record) converts up to the cut and the bag
says so: ``damper_control.incomplete`` in its custom data. A log in an unknown format, a
map that does not fit the DBC or a log without a single sample: one line naming the file,
nothing written.

:func:`bag_to_log` writes a bag as a CAN log: the ``/can/frames`` of a converted log as
they were, else the bag's ride heights and commands encoded into the map's frames.
"""

import math
import os

import can
import numpy as np

from damper_control.bag import BagReader, BagWriter, cdr, topics
from damper_control.bag.writer import check_bag_dir, whole_or_nothing
from damper_control.can import contract as can_contract, port
from damper_control.can.bridge import ControllerLink, NS_PER_S
from damper_control.can.codec import Codec
from damper_control.can.ecu import EcuLink
from damper_control.core.fileio import atomic_output, check_apart

LOG_SUFFIXES = port.LOG_SUFFIXES
CHANNEL = 'can0'


class CanLogError(ValueError):
    """A log or bag that cannot be converted: the message names the file."""


def log_suffix(path):
    """Return the suffix of a CAN log path; CanLogError for a format python-can lacks."""
    try:
        return port.log_suffix(path)
    except ValueError as exc:
        raise CanLogError(str(exc)) from None


def frame_line(msg, mark=None):
    """Return a frame as a candump -L line: ``(t) can0 ID#DATA`` (FD: ``ID##<flags>DATA``)."""
    fid = f'{msg.arbitration_id:08X}' if msg.is_extended_id else f'{msg.arbitration_id:03X}'
    data = bytes(msg.data).hex().upper()
    if msg.is_fd:
        flags = (1 if msg.bitrate_switch else 0) | (2 if msg.error_state_indicator else 0)
        body = f'{fid}##{flags:X}{data}'
    else:
        body = f'{fid}#{data}'
    line = f'({msg.timestamp:.6f}) {CHANNEL} {body}'
    return line if mark is None else f'{line} ; refused={mark}'


def parse_frame_line(line):
    """Return the :class:`can.Message` of a :func:`frame_line` line (any mark dropped)."""
    try:
        head = line.split(' ; ', 1)[0]
        t, _channel, body = head.split()
        fid, sep, data = body.partition('#')
        fd = data.startswith('#')
        flags = int(data[1], 16) if fd else 0
        payload = bytes.fromhex(data[2:] if fd else data)
        return can.Message(timestamp=float(t.strip('()')), arbitration_id=int(fid, 16),
                           is_extended_id=len(fid) > 3, is_fd=fd, bitrate_switch=bool(
                               flags & 1), error_state_indicator=bool(flags & 2),
                           data=payload)
    except (ValueError, IndexError):
        raise ValueError(f'not a frame line: {line!r}') from None


def _cut(path, suffix):
    """Return why a log looks cut short (None: it looks whole)."""
    size = os.path.getsize(path)
    if size == 0:
        return 'the file is empty'
    with open(path, 'rb') as fh:
        if suffix == '.blf':
            head = fh.read(144)
            if len(head) < 144 or head[:4] != b'LOGG':
                return 'no BLF header'
            declared = int.from_bytes(head[16:24], 'little')  # FileStatistics.fileSize
            return None if declared <= size else f'{size} of {declared} bytes'
        if suffix == '.mf4':
            return None
        fh.seek(max(0, size - 256))
        tail = fh.read()
    if not tail.endswith(b'\n'):
        return 'the last line is cut'
    if suffix == '.asc' and b'end triggerblock' not in tail.lower():
        return 'no "End TriggerBlock"'
    return None


def read_log(path):
    """Yield the frames of a log as ``(can.Message, None)``, then ``(None, reason)`` if cut.

    Cut: the file's own end is missing (a text log whose last line has no newline, an ASC
    log without its "End TriggerBlock", a BLF file shorter than its header says) or the
    reader failed on a record; the frames before the cut are yielded.
    """
    suffix = log_suffix(path)
    if not os.path.isfile(path):
        raise CanLogError(f'{path}: no such file')
    cut = _cut(path, suffix)
    try:
        reader = can.LogReader(os.fspath(path))
    except (ValueError, OSError, ImportError, NotImplementedError) as exc:
        raise CanLogError(f'{path}: cannot read: {exc}') from None
    it = iter(reader)
    try:
        while True:
            try:
                msg = next(it)
            except StopIteration:
                if cut is not None:
                    yield None, cut
                return
            except Exception as exc:  # a reader's error on a cut or damaged record
                yield None, cut or f'{type(exc).__name__}: {exc}'
                return
            if msg.is_error_frame or msg.is_remote_frame:
                continue
            yield msg, None
    finally:
        stop = getattr(reader, 'stop', None)
        if stop is not None:
            stop()


def _stamp_ns(t):
    return int(round(t * NS_PER_S))


def log_to_bag(log_path, map_path, out_dir, *, dampers=None, overwrite=False):
    """Convert a CAN log into a bag at ``out_dir``; return a summary dict.

    ``dampers``: the damper names of the bag, one per map corner used (default: the map's
    corner names). Summary: ``samples``, ``frames``, ``refused`` (count per cause),
    ``incomplete`` (the reason, or None).
    """
    log_suffix(log_path)
    contract = can_contract.load(map_path)
    corners = list(contract.corners)
    names = list(corners) if dampers is None else list(dampers)
    if len(names) != len(corners):
        if len(names) > len(corners):
            raise CanLogError(f'{map_path}: {len(names)} dampers, the map has {len(corners)} '
                              'corners')
        corners = corners[:len(names)]
    topics.check_damper_names(names)
    if not os.path.isfile(log_path):
        raise CanLogError(f'{log_path}: no such file')
    check_apart([('bag', out_dir)], [('log', log_path), ('map', map_path),
                                     ('dbc', contract.dbc_path)], error=CanLogError)
    check_bag_dir(out_dir, overwrite)  # refuses before anything is touched
    return _convert(log_path, contract, corners, names, out_dir, overwrite)


def _convert(log_path, contract, corners, names, out_dir, overwrite):
    link = ControllerLink(contract, corners)
    tx = Codec(contract)  # the setpoints as the ECU checks them
    ecu = EcuLink(contract, corners)
    m = len(names)
    ride = cdr.JointStateEncoder(topics.FRAME_ID, tuple(names), n_velocity=-1)
    ride_p = cdr.JointStateEncoder(topics.FRAME_ID, tuple(names), n_velocity=0)
    command = cdr.JointStateEncoder(topics.FRAME_ID, tuple(names), n_position=0,
                                    n_velocity=0, n_effort=m)
    refused: dict = {}
    counts = {'samples': 0, 'frames': 0, 'commands': 0}
    incomplete = None
    has_cur = any('current' in f for f in contract.corners.values())
    has_acc = any(a in contract.fields for a in ('heave', 'roll', 'pitch'))
    # A failure (Ctrl-C too) removes what the writer made: no half bag is left.
    with whole_or_nothing(BagWriter(out_dir, overwrite=overwrite)) as bag:
        bag.add_topic(topics.TOPIC_CLOCK, topics.CLOCK, 'reliable')
        bag.add_topic(topics.TOPIC_RIDE_HEIGHT, topics.JOINT_STATE, 'sensor')
        if has_acc:
            bag.add_topic(topics.TOPIC_BODY_ACCEL, topics.ACCEL_STAMPED, 'sensor')
        bag.add_topic(topics.TOPIC_DAMPING_CMD, topics.JOINT_STATE, 'reliable')
        if has_cur:
            bag.add_topic(topics.TOPIC_DAMPER_CURRENT, topics.JOINT_STATE, 'reliable')
        bag.add_topic(topics.TOPIC_CAN_FRAMES, topics.STRING, 'reliable')
        last_stamp = None
        for msg, cut in read_log(log_path):
            if msg is None:
                incomplete = cut
                break
            counts['frames'] += 1
            t = _stamp_ns(msg.timestamp)
            spec = contract.by_id.get(msg.arbitration_id)
            mark = None
            if spec is not None and spec.direction == 'rx':
                sample = link.on_frame(msg.arbitration_id, msg.data, t)
                mark = link.last_cause
                if sample is not None and (last_stamp is None or sample.stamp_ns > last_stamp):
                    last_stamp = sample.stamp_ns
                    s = sample.stamp_ns
                    bag.write(topics.TOPIC_CLOCK, s, cdr.encode_clock(s))
                    if sample.velocity is None:
                        bag.write(topics.TOPIC_RIDE_HEIGHT, s, ride_p.encode(s, sample.position))
                    else:
                        bag.write(topics.TOPIC_RIDE_HEIGHT, s, ride.encode(
                            s, sample.position, sample.velocity))
                    if has_acc:
                        a = np.nan_to_num(link.accel)
                        bag.write(topics.TOPIC_BODY_ACCEL, s, cdr.encode_accel_stamped(
                            s, topics.FRAME_ID, (0.0, 0.0, a[0]), (a[1], a[2], 0.0)))
                    counts['samples'] += 1
            elif spec is not None:
                dec = tx.decode(msg.arbitration_id, msg.data)
                if not dec.accepted:
                    mark = dec.cause
                elif msg.arbitration_id in {contract.messages[n].frame_id
                                            for n in link.setpoint_messages}:
                    ecu.on_frame(msg.arbitration_id, msg.data)
                    s = ecu.setpoint_stamp_ns
                    s = t if s is None else _unwrap_near(s, last_stamp, contract)
                    if s < 0:  # before the sensor clock's zero: no time for it in a bag
                        mark = 'setpoint_stamp_before_zero'
                    else:
                        bag.write(topics.TOPIC_DAMPING_CMD, s, command.encode(
                            s, (), (), ecu.coefficient))
                        if has_cur:
                            bag.write(topics.TOPIC_DAMPER_CURRENT, s, command.encode(
                                s, (), (), ecu.take_setpoint()))
                        counts['commands'] += 1
            if mark is not None:
                refused[mark] = refused.get(mark, 0) + 1
            bag.write(topics.TOPIC_CAN_FRAMES, t, cdr.encode_string(frame_line(msg, mark)))
        if counts['samples'] == 0:
            raise CanLogError(f'{log_path}: no sample of the map '
                              f'{os.path.basename(contract.path)} in the log '
                              f'({counts["frames"]} frames read)')
        custom = {'damper_control.transport': 'can_log',
                  'damper_control.can_log': os.path.abspath(os.fspath(log_path)),
                  'damper_control.can_map': os.path.abspath(contract.path)}
        if incomplete is not None:
            custom['damper_control.incomplete'] = f'the log was cut: {incomplete}'
        bag.update_custom_data(custom)
    return dict(counts, refused=refused, incomplete=incomplete, path=os.fspath(out_dir))


def _unwrap_near(stamp_ns, ref_ns, contract):
    """Place a setpoint's (wrapped) stamp next to the last sample stamp ``ref_ns``."""
    ref = contract.fields.get('setpoint_stamp')
    if ref_ns is None or ref is None:
        return stamp_ns
    sig = contract.db.get_message_by_name(ref.message).get_signal_by_name(ref.signal)
    modulo = int(round((1 << sig.length) * sig.scale * ref.scale * NS_PER_S))
    k = round((ref_ns - stamp_ns) / modulo)
    return int(stamp_ns + k * modulo)


def bag_to_log(bag_dir, out_path, *, map_path=None, overwrite=False):
    """Write a bag as a CAN log at ``out_path`` (format by suffix); return the frame count.

    The bag's ``/can/frames`` are written as they were; a bag without them (a simulated
    run) needs ``map_path``: its ride heights (sensor frames) and commands (setpoint
    frames) are encoded into the map's messages at their stamps.
    """
    log_suffix(out_path)
    check_apart([('log', out_path)], [('bag', bag_dir), ('map', map_path)], error=CanLogError)
    if os.path.exists(out_path) and not overwrite:
        raise CanLogError(f'{out_path}: exists (overwrite to replace it)')
    try:
        reader = BagReader(bag_dir)
    except (OSError, ValueError) as exc:
        raise CanLogError(f'{bag_dir}: cannot read the bag: {exc}') from None
    if topics.TOPIC_CAN_FRAMES in reader.topics:
        frames = [parse_frame_line(cdr.decode_string(data)) for _t, _ty, _l, data in
                  reader.messages((topics.TOPIC_CAN_FRAMES,))]
    elif map_path is None:
        raise CanLogError(f'{bag_dir}: no {topics.TOPIC_CAN_FRAMES} in the bag: give the '
                          'signal map to encode its topics')
    else:
        frames = _encode_bag(reader, can_contract.load(map_path))
    with atomic_output(out_path) as tmp:
        with can.Logger(tmp) as writer:
            for msg in frames:
                writer.on_message_received(msg)
    return len(frames)


def _encode_bag(reader, contract):
    from damper_control.bag import read_series
    series = read_series(reader)
    names = list(series['names'])
    corners = list(contract.corners)[:len(names)]
    ecu, link = EcuLink(contract, corners), ControllerLink(contract, corners)
    timing = {r.can_id: r.R for r in contract.timing()}
    ext = contract.bus.extended
    cur = series.get('current')
    frames = []
    vel = series['velocity'] if series['velocity'].shape[1] else None
    for k, t_ns in enumerate(series['t_ns']):
        t = int(t_ns) / NS_PER_S
        accel = None
        if k < series['accel_linear'].shape[0]:
            accel = np.array([series['accel_linear'][k, 2], *series['accel_angular'][k, :2]])
        for fid, data, is_fd in ecu.sensor_frames(int(t_ns), series['position'][k],
                                                  None if vel is None else vel[k], accel):
            frames.append(can.Message(timestamp=t + timing[fid], arbitration_id=fid,
                                      data=data, is_fd=is_fd, bitrate_switch=is_fd,
                                      is_extended_id=ext))
        if k < series['command'].shape[0]:
            c = series['command'][k]
            i = None if cur is None or k >= cur.shape[0] else cur[k]
            for fid, data, is_fd in link.setpoints(int(series['cmd_stamp_ns'][k]), c, i):
                frames.append(can.Message(timestamp=t + timing[fid], arbitration_id=fid,
                                          data=data, is_fd=is_fd, bitrate_switch=is_fd,
                                          is_extended_id=ext))
    frames.sort(key=lambda f: f.timestamp)
    if not math.isfinite(frames[-1].timestamp if frames else 0.0):
        raise CanLogError('frame times are not finite')
    return frames
