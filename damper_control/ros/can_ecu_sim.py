"""The damper-ECU simulator inside the bridge's process: the plant behind the ECU on the bus.

python-can's ``virtual`` bus does not leave its process, so a car-less test of the chain
(controller over DDS -> can_bridge_node -> bus -> ECU) runs the ECU here: a timer of the
node at the map's sample period steps :class:`sim_plant.can_vehicle.CanVehicle` (the plant
with a vehicle configuration, the ECU's setpoint supervision and coil model) on its own
handle of the bus. Real time, not lockstep: a late timer is a late ECU cycle, as on a car.
"""

from rclpy.clock import Clock, ClockType

from damper_control.can.port import BusPort, open_bus
from damper_control.core.paths import config_path


class EcuSimulator:
    """The ECU and vehicle on the bus, driven by a timer of ``node`` (see the module)."""

    def __init__(self, node, contract, corners, plant_config, interface, channel, duration):
        import can

        from sim_plant import can_vehicle
        from sim_plant.scenario import Scenario
        self._can = can
        path = plant_config if plant_config.startswith('/') else config_path(plant_config)
        scn = Scenario(plant_config=path, duration=float(duration), dt=1.0 / contract.rate)
        setup = can_vehicle.build(scn, contract, corners)
        self.vehicle = setup.vehicle
        fd = contract.bus.fd
        self._port = BusPort(open_bus(interface, channel, fd=fd))
        self._ext = contract.bus.extended
        self._node = node
        self._dt = scn.dt
        self._timer = None
        self.k = 0
        self.done = False

    def start(self):
        """Start the ECU cycles (a steady-clock timer at the sample period)."""
        if self._timer is None:
            self._timer = self._node.create_timer(
                self._dt, self._cycle, clock=Clock(clock_type=ClockType.STEADY_TIME))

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
        for msg in self._port.recv_all():
            v.on_frame(msg.arbitration_id, msg.data)
        t_ns = int(round(self.k * self._dt * 1e9))
        for fid, data, is_fd in v.cycle(t_ns):
            self._port.send(self._can.Message(arbitration_id=fid, data=data, is_fd=is_fd,
                                              bitrate_switch=is_fd,
                                              is_extended_id=self._ext))
        v.advance()
        self.k += 1
