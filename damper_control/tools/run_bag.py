"""Write a simulated run as a rosbag2 bag (MCAP), with the topics the DDS nodes publish.

Topic contract (the nodes, the recorder and analyze_bag share it):

- ``/suspension/ride_height`` sensor_msgs/JointState: one name per damper, position =
  damper deflection from static (m), velocity = v_d (m/s, extension positive), as measured
  (with sensor noise when the model has it);
- ``/suspension/damping_cmd`` sensor_msgs/JointState: effort = commanded damping
  coefficient (N s/m), header stamp = the stamp of the sample it answers;
- ``/suspension/body_accel`` geometry_msgs/AccelStamped: sprung heave acceleration
  linear.z (m/s^2), roll angular.x and pitch angular.y (rad/s^2) where the model has them;
- ``/suspension/body_motion`` sensor_msgs/JointState: names ``<damper>/sprung`` and
  ``<damper>/unsprung``, velocity = absolute vertical velocity (m/s), effort = absolute
  vertical acceleration (m/s^2), position 0 (what skyhook, ADD and groundhook need);
- ``/clock`` rosgraph_msgs/Clock;
- with ``tyre_load`` only (opt-in): ``/suspension/tyre_load`` sensor_msgs/JointState, one
  name per tyre, effort = dynamic tyre load (N, compression positive), registered and
  written after the others: the other messages are the same, byte for byte, with or without
  it.
- ``/suspension/damper_current`` sensor_msgs/JointState (only with a damper map): effort =
  the valve current commanded (A), header stamp = the answered sample's.

With real sensors (a vehicle configuration,
:func:`damper_control.tools.inproc.run_stepwise`) ride_height carries what the sensor
reports: the ADC reading as position and, for a position-only sensor, no velocity;
body_motion's sprung effort is the
accelerometer reading the laws saw. body_accel stays the true body acceleration (the
comfort figures are the body's, not the sensor's).

Header stamps and log times are simulation time (sample k at k * dt), so the same scenario
and seed give the same bytes.
"""

import numpy as np

from damper_control.bag import cdr as msg_codec, topics
from damper_control.bag.writer import BagWriter, whole_or_nothing
from sim_plant.scenario import provenance

TOPICS = (
    (topics.TOPIC_RIDE_HEIGHT, topics.JOINT_STATE, 'sensor'),
    (topics.TOPIC_DAMPING_CMD, topics.JOINT_STATE, 'reliable'),
    (topics.TOPIC_BODY_ACCEL, topics.ACCEL_STAMPED, 'sensor'),
    (topics.TOPIC_BODY_MOTION, topics.JOINT_STATE, 'sensor'),
    (topics.TOPIC_CLOCK, topics.CLOCK, 'reliable'),
)


def run_custom_data(run, transport='inproc'):
    """Return the provenance of a run in this process (:func:`sim_plant.scenario.provenance`).

    ``transport``: ``'inproc'``, or ``'can'`` for a run over CAN (tools/canrun).
    """
    return provenance(run.scenario, run.description, run.plant, transport)


def write_run_bag(out_dir, run, *, overwrite=False, frame_id=topics.FRAME_ID, tyre_load=False,
                  transport='inproc'):
    """Write an :class:`~damper_control.tools.inproc.InprocRun` to ``out_dir``; -> the path."""
    return write_parts_bag(out_dir, run, run.parts(), overwrite=overwrite, frame_id=frame_id,
                           tyre_load=tyre_load, transport=transport)


def write_stream_bag(out_dir, stream, *, n_steps=None, overwrite=False, frame_id=topics.FRAME_ID,
                     sink=None, tyre_load=False):
    """Simulate an :class:`~damper_control.tools.inproc.InprocStream` in parts into ``out_dir``.

    The simulation holds one part (``n_steps`` samples, default the stream's); the bag is
    byte for byte the one :func:`write_run_bag` writes from the single pass. Returns the
    path; ``sink``: see :func:`write_parts_bag`.
    """
    parts = stream.parts() if n_steps is None else stream.parts(n_steps)
    return write_parts_bag(out_dir, stream, parts, overwrite=overwrite, frame_id=frame_id,
                           sink=sink, tyre_load=tyre_load)


def stamp_step_ns(dt):
    """Return the stamp step of a simulated run's samples (ns): sample k is stamped k times it."""
    return int(round(dt * 1e9))


def write_parts_bag(out_dir, run, parts, *, overwrite=False, frame_id=topics.FRAME_ID,
                    sink=None, tyre_load=False, transport='inproc'):
    """Write consecutive parts of ``run`` as one bag; returns the path.

    ``parts``: an iterable of ``(SimResult (P = 1), v_noise (n, m), p_noise (n, m))``, the
    sensor noise of the part's samples; ``run`` gives the scenario, plant, description and
    length (InprocRun or InprocStream); each part's samples are written as they come. If a
    part fails (or Ctrl-C), the unfinished bag is removed: no half file, and only what the
    writer made goes (an ``out_dir`` that was there stays, with any file of the user's:
    :func:`~damper_control.bag.writer.check_bag_dir` refuses those). ``sink``: called
    with each part's rows as :func:`damper_control.bag.read_series` would read them back
    from the bag (a dict: t_ns, accel_stamp_ns (k,), position, velocity, command (k, m),
    accel_linear, accel_angular (k, 3): the same values), e.g. to score the run part by
    part (tools.analysis.RunMetrics). ``tyre_load`` adds the opt-in
    ``/suspension/tyre_load`` topic (SimResult.tyre_load).
    """
    return _write_parts(out_dir, run, parts, overwrite, frame_id, sink, tyre_load, transport)


def _write_parts(out_dir, run, parts, overwrite, frame_id, sink, want_tyre, transport):
    plant = run.plant
    names = plant.damper_names
    # What real sensors reported and the valve currents (InprocRun of run_stepwise, one
    # part); None for the ideal damper and sensors.
    meas = getattr(run, 'measured', None)
    currents = getattr(run, 'currents', None)
    ride = msg_codec.JointStateEncoder(frame_id, names, n_velocity=0 if (
        meas is not None and meas['velocity'] is None) else -1)
    command = msg_codec.JointStateEncoder(frame_id, names, n_position=0, n_velocity=0,
                                          n_effort=plant.n_dampers)
    motion = msg_codec.JointStateEncoder(frame_id, topics.body_motion_names(names),
                                         n_position=0, n_effort=2 * plant.n_dampers)
    zeros3 = np.zeros(3)
    custom = run_custom_data(run, transport)
    with whole_or_nothing(BagWriter(out_dir, overwrite=overwrite, custom_data=custom)) as bag:
        for topic, msg_type, qos in TOPICS:
            bag.add_topic(topic, msg_type, qos)
        if currents is not None:
            bag.add_topic(topics.TOPIC_DAMPER_CURRENT, topics.JOINT_STATE, 'reliable')
        # A run with injected faults (tools.faulted): the samples the controller was not
        # sent are not in the bag either, and its /diagnostics are.
        sent = None if meas is None else meas.get('sent')
        body_sent = None if meas is None else meas.get('body_sent')
        diags = () if meas is None else meas.get('diagnostics', ())
        if meas is not None and 'diagnostics' in meas:
            bag.add_topic(topics.TOPIC_DIAGNOSTICS, topics.DIAGNOSTIC_ARRAY, 'reliable')
        j = 0
        if want_tyre:
            tyre = msg_codec.JointStateEncoder(frame_id, plant.tyre_names, n_position=0,
                                               n_velocity=0, n_effort=plant.n_road)
            bag.add_topic(topics.TOPIC_TYRE_LOAD, topics.JOINT_STATE, 'sensor')
        k0 = 0
        for res, v_noise, p_noise in parts:
            n = res.t.shape[0]
            dt_ns = stamp_step_ns(res.dt)
            if meas is None:
                defl = res.deflection[0] + p_noise
                v_d = res.v_d[0] + v_noise
            else:
                defl, v_d = meas['position'][k0:k0 + n], meas['velocity']
                v_d = () if v_d is None else v_d[k0:k0 + n]
            cmd = res.command[0]
            acc = res.body_accel[0]
            motion_v = np.empty((n, 2 * plant.n_dampers))
            motion_a = np.empty_like(motion_v)
            # Summed as the kernel measured them for the law (SimResult.measure).
            motion_v[:, 0::2] = res.measure(plant.C_zs_vel)[0]
            motion_v[:, 1::2] = res.measure(plant.C_zu_vel)[0]
            motion_a[:, 0::2] = res.measure(plant.C_zs_vel, 'xdot')[0]
            motion_a[:, 1::2] = res.measure(plant.C_zu_vel, 'xdot')[0]
            if meas is not None:
                motion_a[:, 0::2] = meas['zs_ddot'][k0:k0 + n]
            loads = res.tyre_load[0] if want_tyre else None
            for k in range(n):
                t = (k0 + k) * dt_ns
                bag.write(topics.TOPIC_CLOCK, t, msg_codec.encode_clock(t))
                if sent is None or sent[k0 + k]:
                    bag.write(topics.TOPIC_RIDE_HEIGHT, t, ride.encode(
                        t, defl[k], v_d[k] if len(v_d) else ()))
                if body_sent is None or body_sent[k0 + k]:
                    bag.write(topics.TOPIC_BODY_MOTION, t,
                              motion.encode(t, (), motion_v[k], motion_a[k]))
                bag.write(topics.TOPIC_BODY_ACCEL, t, msg_codec.encode_accel_stamped(
                    t, frame_id, (0.0, 0.0, acc[k, 0]), (acc[k, 1], acc[k, 2], zeros3[2])))
                bag.write(topics.TOPIC_DAMPING_CMD, t, command.encode(t, (), (), cmd[k]))
                if currents is not None:
                    bag.write(topics.TOPIC_DAMPER_CURRENT, t,
                              command.encode(t, (), (), currents[k0 + k]))
                if loads is not None:
                    bag.write(topics.TOPIC_TYRE_LOAD, t, tyre.encode(t, (), (), loads[k]))
                while j < len(diags) and diags[j][0] <= t:
                    bag.write(topics.TOPIC_DIAGNOSTICS, diags[j][0], diags[j][1])
                    j += 1
            if sink is not None:
                stamp = np.arange(k0, k0 + n, dtype=np.int64) * dt_ns
                lin, ang = np.zeros((n, 3)), np.zeros((n, 3))
                lin[:, 2], ang[:, :2] = acc[:, 0], acc[:, 1:3]
                sink({'t_ns': stamp, 'accel_stamp_ns': stamp, 'position': defl,
                      'velocity': v_d if len(v_d) else np.full((n, len(names)), np.nan),
                      'command': cmd, 'accel_linear': lin, 'accel_angular': ang})
            k0 += n
    return out_dir
