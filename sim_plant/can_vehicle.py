"""The damper ECU and the vehicle on the bus: the plant, speaking only CAN frames.

:class:`CanVehicle` wraps a plant stepper (a vehicle configuration,
:class:`sim_plant.hardware.HardwareStepper`) with the ECU's CAN-side logic of
:mod:`damper_control.can.ecu`. One ECU cycle, :meth:`CanVehicle.cycle`:

1. the setpoints received since the last cycle go through the supervisor (hold, ramp to
   the fallback current, trouble code; de-energized only on an internal fault);
2. the coil current model gives the measured current (lag and overshoot, apart from the
   command) for the status frame;
3. the sensors are read at the sample instant and the sensor and status frames returned;
   :meth:`CanVehicle.advance` then lets the applied current enter the plant's valve model
   (delay, lag, slew) for the step to the next sample.

The ECU applies a setpoint at its first cycle after it arrived: one sample of delay on top
of the plant's own ``command_delay`` (an inproc run with ``command_delay`` d is the CAN run
of a plant with d - 1, :func:`plant_delay_for`).
"""

from dataclasses import dataclass, replace

import numpy as np

from damper_control.can.ecu import CoilCurrent, EcuLink, EcuParams, SetpointSupervisor
from sim_plant.hardware import initial_command, make_stepper
from sim_plant.road import build_road
from sim_plant.scenario import (controller_defaults, load_scenario_plant, reference_for,
                                strategy_law)


def with_delay(plant, delay):
    """Return ``plant`` with its valve's ``command_delay`` set to ``delay`` samples."""
    hw = plant.hardware
    return replace(plant, hardware=replace(hw, valve=replace(hw.valve, command_delay=delay)))


def corners_for(contract, dampers):
    """Return the map's corners for the damper names: a same-named corner, else in order."""
    names = list(contract.corners)
    if all(d in names for d in dampers):
        return list(dampers)
    if len(dampers) > len(names):
        raise ValueError(f'{contract.path}: {len(dampers)} dampers, the map has '
                         f'{len(names)} corners')
    return names[:len(dampers)]


@dataclass(frozen=True)
class CanSetup:
    """A scenario's vehicle behind the ECU, ready to run.

    The scenario (dt filled), the plant as configured, law, params, description, road, the
    map's corner of each damper and the :class:`CanVehicle`.
    """

    scenario: object
    plant: object
    law: int
    params: np.ndarray
    description: dict
    road: np.ndarray
    corners: list
    vehicle: object


def _prepare(scn, contract, corners, what, delay_of=None, law=None):
    """Return ``(scenario, plant, law, params, description, road, corners, stepper)``.

    ``delay_of``: the stepper's ``command_delay`` from the plant's (None: as configured);
    ``law``: ``(code, params, description)`` (None: the scenario's).
    """
    plant, scn = load_scenario_plant(scn)
    if plant.hardware.ideal or plant.hardware.damper_map is None:
        raise ValueError(f'{what}: needs a vehicle configuration with a damper map '
                         '(--plant-config, e.g. config/quarter_car_vehicle.yaml)')
    law, params, desc = strategy_law(scn, plant) if law is None else law
    road = build_road(scn, plant)
    corners = corners_for(contract, plant.damper_names) if corners is None else list(corners)
    stepped = plant if delay_of is None else with_delay(
        plant, delay_of(plant.hardware.valve.command_delay))
    stepper = make_stepper(stepped, scn.dt, road, seed=scn.seed,
                           c_ref=reference_for(plant, law, params))
    return scn, plant, law, params, desc, road, corners, stepper


def build(scn, contract, corners=None, ecu=None, keys=None):
    """Return the :class:`CanSetup` of a scenario with a vehicle configuration.

    The plant's ``command_delay`` d (>= 1) is the whole loop's: the stepper runs with d - 1
    (the ECU's cycle is the other sample). ``keys``: the SecOC keys of the map's
    authenticated messages. ValueError without a damper map.
    """
    scn, plant, law, params, desc, road, corners, stepper = _prepare(
        scn, contract, corners, 'run over CAN', plant_delay_for)
    vehicle = CanVehicle(stepper, contract, corners, EcuParams() if ecu is None else ecu,
                         keys)
    return CanSetup(scn, plant, law, params, desc, road, corners, vehicle)


def plant_delay_for(command_delay):
    """Return the plant's command_delay whose CAN run equals an inproc run's ``command_delay``."""
    if command_delay < 1:
        raise ValueError(f'command_delay {command_delay!r}: a run over CAN has at least one '
                         'sample (the ECU applies a setpoint at its next cycle)')
    return command_delay - 1


class CanVehicle:
    """A plant stepper behind an ECU on the bus (see the module docstring).

    Parameters
    ----------
    stepper : sim_plant.hardware.HardwareStepper
        The plant (with a damper map: the commands are valve currents in A).
    contract : damper_control.can.contract.Contract
    corners : sequence of str
        The map's corner of each damper ``(m,)``.
    params : damper_control.can.ecu.EcuParams
    keys : dict or None
        The SecOC keys of the map's authenticated messages.
    """

    def __init__(self, stepper, contract, corners, params, keys=None):
        self.stepper = stepper
        plant = stepper.plant
        self.link = EcuLink(contract, corners, keys)
        self.params = params
        self.supervisor = SetpointSupervisor(params, plant.n_dampers, stepper.dt,
                                             initial=initial_command(plant))
        self.coil = CoilCurrent(params, plant.n_dampers, stepper.dt,
                                initial=initial_command(plant))
        self.applied = self.supervisor.out
        self.measured = self.coil.out
        self.last_sample = None

    def on_frame(self, frame_id, data):
        """Take a frame from the bus (setpoints are kept until the next cycle)."""
        self.link.on_frame(frame_id, data)

    def cycle(self, stamp_ns):
        """Start ECU cycle k: apply what arrived before it, read the sensors; -> frames.

        The supervisor takes the setpoints received since the last cycle, the coil model
        steps with the current it applies, the sensors are read at t_k; returns the sensor
        and status frames ``[(frame_id, data, is_fd)]``. :meth:`advance` then steps the plant
        with that current.
        """
        self.supervisor.step(self.link.take_setpoint())
        self.coil.step(self.applied)
        s = self.stepper.sample()
        self.last_sample = s
        accel = np.full(3, np.nan)
        accel[:min(3, s.body_accel.shape[0])] = s.body_accel[:3]
        frames = self.link.sensor_frames(stamp_ns, s.deflection, s.v_d, accel)
        frames += self.link.status_frames(self.measured, self.supervisor.ecu_state(),
                                          self.supervisor.dtc)
        return frames

    def advance(self):
        """Step the plant to the next sample with the current this cycle applies."""
        self.stepper.step(self.applied)


class SplitVehicle:
    """A plant stepper behind an ECU that runs the curve itself (the production split).

    The ECU (:class:`damper_control.can.split.SplitEcu`) reads the plant's sensors every
    sample (hard-wired: no bus between them), runs the curve law and applies the current
    at once; the plant's own ``command_delay`` stays as configured. Every ``every`` samples
    (the link's period) it sends its sensor and status frames, the status with the active
    curve's version.

    Parameters
    ----------
    stepper : sim_plant.hardware.HardwareStepper
        The plant (with a damper map).
    contract : damper_control.can.contract.Contract
        The split's map (``config/can/damper_split.yaml``).
    corners : sequence of str
        The map's corner of each damper ``(m,)``.
    params : damper_control.can.ecu.EcuParams
        The coil model and the fallback current.
    curve : damper_control.core.curves.MultipointCurve or None
        The curve the ECU was flashed with, or None (the fallback current until one comes).
    cutoff_hz : float
        The v_d estimator's cut-off.
    """

    def __init__(self, stepper, contract, corners, params, curve, cutoff_hz):
        from damper_control.can.split import SplitEcu
        self.stepper = stepper
        plant = stepper.plant
        mp = plant.hardware.damper_map
        self.every = _every(contract.rate, stepper.dt)
        self.ecu = SplitEcu(contract, plant.n_dampers, plant.c_min, plant.c_max,
                            mp.inverse_arrays(), cutoff_hz, params.fallback_current, curve)
        self.link = EcuLink(contract, corners)
        self.coil = CoilCurrent(params, plant.n_dampers, stepper.dt,
                                initial=initial_command(plant))
        self.last_sample = None

    def on_frame(self, frame_id, data, t_ns):
        """Take a frame from the bus (used from the next cycle on)."""
        self.ecu.on_frame(frame_id, data, t_ns)

    def cycle(self, k, stamp_ns):
        """ECU cycle k at ``stamp_ns``: sensors, the curve law, the current; -> frames."""
        s = self.stepper.sample()
        self.last_sample = s
        cur = self.ecu.cycle(stamp_ns, s.deflection, s.v_d)
        self.coil.step(cur)
        if k % self.every:
            return []
        version = self.ecu.curve_version
        frames = self.link.sensor_frames(stamp_ns, s.deflection, s.v_d)
        frames += self.link.status_frames(self.coil.out, 0, 0,
                                          active_curve=0 if version is None else version)
        return frames

    def advance(self):
        """Step the plant to the next sample with the current of this cycle."""
        self.stepper.step(self.ecu.out)


def _every(rate, dt):
    """Return the plant samples per link period (the link's rate must divide the plant's)."""
    n = 1.0 / (rate * dt)
    if abs(n - round(n)) > 1e-9 or round(n) < 1:
        raise ValueError(f'the production split: the link period 1/{rate:g} s is not a whole '
                         f'number of plant samples ({dt:g} s)')
    return int(round(n))


def build_split(scn, contract, curve, corners=None, ecu=None, flashed=True, cutoff_hz=None,
                description=None):
    """Return the :class:`CanSetup` of a scenario behind the split ECU.

    ``curve``: the scenario's curve; ``cutoff_hz``: the estimator's (None: the
    controller's default); ``flashed``: the ECU boots with it (else with none,
    the fallback current until a curve arrives); ``description``: the law's (None: the
    scenario's; a curve set's run gives its own). The plant keeps its ``command_delay``
    (the loop does not cross the bus). ValueError without a damper map.
    """
    from damper_control.core import laws
    law = None if description is None else (laws.CURVE, np.asarray(curve.packed), description)
    scn, plant, law, params, desc, road, corners, stepper = _prepare(
        scn, contract, corners, 'the production split', law=law)
    if cutoff_hz is None:
        cutoff_hz = float(controller_defaults()['velocity_cutoff_hz'])  # the controller's
    vehicle = SplitVehicle(stepper, contract, corners, EcuParams() if ecu is None else ecu,
                           curve if flashed else None, cutoff_hz)
    return CanSetup(scn, plant, law, params, desc, road, corners, vehicle)
