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
from sim_plant.scenario import load_scenario_plant, reference_for, strategy_law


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


def build(scn, contract, corners=None, ecu=None):
    """Return the :class:`CanSetup` of a scenario with a vehicle configuration.

    The plant's ``command_delay`` d (>= 1) is the whole loop's: the stepper runs with d - 1
    (the ECU's cycle is the other sample). ValueError without a damper map.
    """
    plant, scn = load_scenario_plant(scn)
    if plant.hardware.ideal or plant.hardware.damper_map is None:
        raise ValueError('run over CAN: needs a vehicle configuration with a damper map '
                         '(--plant-config, e.g. config/quarter_car_vehicle.yaml)')
    law, params, desc = strategy_law(scn, plant)
    road = build_road(scn, plant)
    corners = corners_for(contract, plant.damper_names) if corners is None else list(corners)
    delay = plant_delay_for(plant.hardware.valve.command_delay)
    stepper = make_stepper(with_delay(plant, delay), scn.dt, road, seed=scn.seed,
                           c_ref=reference_for(plant, law, params))
    vehicle = CanVehicle(stepper, contract, corners, EcuParams() if ecu is None else ecu)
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
    """

    def __init__(self, stepper, contract, corners, params):
        self.stepper = stepper
        plant = stepper.plant
        self.link = EcuLink(contract, corners)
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
