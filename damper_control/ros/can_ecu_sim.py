"""The damper-ECU simulator inside the bridge's process: the plant behind the ECU on the bus.

python-can's ``virtual`` bus does not leave its process, so a car-less test of the chain
(controller over DDS -> can_bridge_node -> bus -> ECU) runs the ECU here: a timer of the
node at the map's sample period steps :class:`sim_plant.can_vehicle.CanVehicle` (the plant
with a vehicle configuration, the ECU's setpoint supervision and coil model) on its own
handle of the bus. The plant's ``command_delay`` is the schedule's (docs/can.md).

``pace``: ``'realtime'`` (a cycle per sample period of the steady clock: a late timer is a
late ECU cycle, as on a car) or ``'lockstep'`` (the first cycle waits until the bridge's
topics are matched, every later one until the setpoint of the last sample is in, at most
``lockstep_timeout`` s: deterministic, as fast as the chain answers; its bag equals the
in-process run over CAN of the same scenario).

With a production-split map the simulator is the split's ECU
(:class:`sim_plant.can_vehicle.SplitVehicle`): the curve law at the plant configuration's
rate on its own sensors, the curve, mode and road class from the bus, its sensor and status
frames every link period (real time only).
"""

import time


from rclpy.clock import Clock, ClockType

from damper_control.can.port import BusPort, open_bus
from damper_control.core.paths import config_path


class EcuSimulator:
    """The ECU and vehicle on the bus, driven by a timer of ``node`` (see the module)."""

    def __init__(self, node, contract, corners, plant_config, interface, channel, duration,
                 pace='realtime', lockstep_timeout=1.0, curve=None, scenario=None):
        import can

        from damper_control.can import budget
        from sim_plant import can_vehicle
        from sim_plant.scenario import load_scenario_plant, Scenario
        if pace not in ('realtime', 'lockstep'):
            raise ValueError(f"ecu_pace: expected 'realtime' or 'lockstep', got {pace!r}")
        self._can = can
        self.pace = pace
        self._timeout = float(lockstep_timeout)
        path = plant_config if plant_config.startswith('/') else config_path(plant_config)
        self.split = contract.curve_segment is not None
        if self.split:
            # the production split: the ECU runs the curve at the configuration's rate and
            # delay, booting without a curve (the fallback current until the bridge's is in)
            if pace != 'realtime':
                raise ValueError("ecu_pace: a production-split map runs 'realtime' only (no "
                                 'setpoint to wait for)')
            from damper_control.core import curves
            scn = Scenario(plant_config=path, duration=float(duration), strategy='curve',
                           curve=curve)
            scn = load_scenario_plant(scn)[1]
            setup = can_vehicle.build_split(scn, contract, curves.load_curve(curve)[0],
                                            corners, flashed=False)
        elif scenario is not None:  # run_scenario's: its road, seed, overrides and rate
            scn = scenario
            setup = can_vehicle.build(scn, contract, corners)
        else:  # the vehicle configuration on the default road, the map's rate
            delay = budget.budget(contract, contract.rate).command_delay
            scn = Scenario(plant_config=path, duration=float(duration),
                           dt=1.0 / contract.rate,
                           plant_overrides=(('damper.command_delay', float(delay)),))
            setup = can_vehicle.build(scn, contract, corners)
        self.vehicle = setup.vehicle
        fd = contract.bus.fd
        self._port = BusPort(open_bus(interface, channel, fd=fd))
        self._ext = contract.bus.extended
        self._node = node
        self._dt = scn.dt
        self._timer = None
        self._last_cycle = None
        self.k = 0
        self.n_samples = setup.vehicle.stepper.n_steps
        self.done = False
        self.waited_out = 0  # lockstep cycles that went on without the setpoint (timeout)

    def start(self):
        """Start the ECU cycles (a steady-clock timer at the sample period)."""
        if self._timer is None:
            period = self._dt if self.pace == 'realtime' else 0.0002
            self._timer = self._node.create_timer(
                period, self._cycle, clock=Clock(clock_type=ClockType.STEADY_TIME))

    def stop(self):
        """Stop the ECU cycles."""
        if self._timer is not None:
            self._timer.cancel()
            self._node.destroy_timer(self._timer)
            self._timer = None

    def close(self):
        """Stop and close the ECU's bus handle."""
        self.stop()
        self._port.shutdown()

    def _cycle(self):
        v = self.vehicle
        if v.stepper.done:
            self.done = True
            self.stop()
            return
        t_ns = int(round(self.k * self._dt * 1e9))
        for msg in self._port.recv_all():
            if self.split:
                v.on_frame(msg.arbitration_id, msg.data, t_ns)
            else:
                v.on_frame(msg.arbitration_id, msg.data)
        if self.pace == 'lockstep' and not self._may_cycle():
            return
        for fid, data, is_fd in (v.cycle(self.k, t_ns) if self.split else v.cycle(t_ns)):
            self._port.send(self._can.Message(arbitration_id=fid, data=data, is_fd=is_fd,
                                              bitrate_switch=is_fd,
                                              is_extended_id=self._ext))
        v.advance()
        self.k += 1
        # the lockstep wait counts from here: the cycle's own time (its first one compiles
        # the plant's kernels with an empty numba cache: seconds) is no wait for the answer
        self._last_cycle = time.monotonic()

    def _may_cycle(self):
        """Lockstep: the first cycle once the bridge is matched, the next on the setpoint."""
        if self.k == 0:
            return self._node.chain_ready()
        if self.vehicle.link.has_setpoint():
            return True
        if time.monotonic() - self._last_cycle > self._timeout:
            self.waited_out += 1  # the controller fell silent: the ECU's own fallback acts
            return True
        return False
