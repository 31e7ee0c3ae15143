"""The car: controller_node and can_bridge_node, brought up in order by their lifecycles.

    ros2 launch damper_control car.launch.py [signal_map:=can/damper_fd.yaml]
        [interface:=socketcan] [channel:=can0] [dampers:=qc] [corners:=FL]
        [damper_map:=dampers/quarter_car_cdc.yaml] [curve:=<params file>]
        [ecu_simulator:=quarter_car_vehicle.yaml] [bag:=runs/car] [can_log:=runs/car.blf]

Both nodes start unconfigured (``autostart:=false``); the launch configures the controller,
then (once it is inactive) the bridge, then activates the controller and, once it is active,
the bridge: no frame leaves before the controller can answer. Each step reads the node's
state before and after its transition, every call bounded (damper_control.ros.bringup): an
answer or transition event lost to a node that has not yet discovered the launch (under
load, seconds) is asked for again, not waited for forever. At a stop (Ctrl-C) the bridge
stops sending at once and the controller after it (the reverse order): the ECU's own
timeout then takes over (hold, then its fallback current), as it would with a dead link.

``ecu_simulator:=<vehicle plant configuration>`` runs the damper-ECU simulator in the
bridge's process on python-can's ``virtual`` bus (which does not leave its process): the
whole chain without a car. On a car: ``interface:=socketcan channel:=can0`` with the
bitrates set by ``ip link set can0 type can bitrate 500000 dbitrate 2000000 fd on``.
``bag:=DIR`` adds recorder_node for the chain's topics (ride_height, body_accel,
damping_cmd, damper_current, diagnostics; analyze_bag reads it), ``can_log:=FILE`` makes the
bridge write every frame it receives and sends to a CAN log: a drive's bag and bus log.
Choose a free ROS_DOMAIN_ID and ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST yourself.

A production-split map (``signal_map:=can/damper_split.yaml``: the ECU runs the curve
itself) brings up the bridge alone (configure, activate): it sends ``curve`` (the same
parameter file), ``split_mode`` and ``road_class`` to the ECU; the bag records ride_height
(the ECU's 10 ms heights) and diagnostics.
"""

import os

from ament_index_python.packages import get_package_share_directory
from launch import LaunchDescription
from launch.actions import DeclareLaunchArgument, EmitEvent, OpaqueFunction
from launch.actions import RegisterEventHandler
from launch.substitutions import LaunchConfiguration
from launch_ros.actions import LifecycleNode

from damper_control.ros.bringup import bring_up

ARGS = {
    'signal_map': ('can/damper_fd.yaml', 'the signal map under config/ (or absolute)'),
    'interface': ('virtual', 'python-can interface (socketcan on a car)'),
    'channel': ('damper_control', 'python-can channel (can0 on a car)'),
    'dampers': ('qc', 'damper names, comma-separated'),
    'corners': ('', "the map's corner of each damper, comma-separated ('': by order)"),
    'damper_map': ('dampers/quarter_car_cdc.yaml', 'the valve map: the controller answers '
                   'with currents'),
    'curve': ('', 'curve parameter file (default: config/curves/quarter_car_vehicle_D.yaml)'),
    'model': ('quarter_car', 'vehicle model of config/'),
    'ecu_simulator': ('', "a vehicle plant configuration: the ECU simulator in the bridge's "
                      "process ('': a real ECU)"),
    'ecu_duration': ('3600.0', "the simulator's road length, s"),
    'ecu_pace': ('realtime', "the simulator's pace: realtime or lockstep"),
    'bag': ('', "record the car's topics to this bag directory ('': none)"),
    'can_log': ('', 'the bridge writes every frame to this CAN log (.log, .asc, .blf, .mf4; '
                'empty: none)'),
    'road_class': ('', "a production-split map: the road class sent (A-H; '': unknown)"),
    'split_mode': ('curve', "a production-split map: the ECU's mode (curve, passive, off)"),
}


def _list(text):
    return [x.strip() for x in text.split(',') if x.strip()]


def _is_split(share, signal_map):
    """Return True for a production-split map (it names a curve_segment message)."""
    from damper_control.can import contract
    path = signal_map
    if not os.path.isabs(path):
        path = os.path.join(share, 'config', path)
    return contract.load(path).curve_segment is not None


def _bridge(arg, dampers, **extra):
    """Return can_bridge_node, unconfigured, with the launch's bus arguments and ``extra``."""
    return LifecycleNode(
        package='damper_control', executable='can_bridge_node', name='can_bridge_node',
        namespace='', output='screen',
        parameters=[{'signal_map': arg['signal_map'], 'interface': arg['interface'],
                     'channel': arg['channel'], 'dampers': dampers,
                     'corners': _list(arg['corners']) or [''], 'autostart': False,
                     'ecu_simulator': arg['ecu_simulator'],
                     'ecu_duration': float(arg['ecu_duration']), 'can_log': arg['can_log'],
                     **extra}])


def _split_nodes(arg, curve, dampers):
    """Return the production split's actions: the bridge alone, configured then activated."""
    bridge = _bridge(arg, dampers, curve=curve, road_class=arg['road_class'],
                     split_mode=arg['split_mode'], qos='reliable')
    recorder = []
    if arg['bag']:
        from launch_ros.actions import Node
        recorder = [Node(package='damper_control', executable='recorder_node',
                         name='recorder_node', output='screen',
                         parameters=[{'bag': arg['bag'],
                                      'topics': ['/suspension/ride_height', '/diagnostics'],
                                      'custom_data': ['damper_control.transport=can_split',
                                                      'damper_control.launch=car.launch.py',
                                                      f'damper_control.model={arg["model"]}',
                                                      'damper_control.mode=curve']}])]
    order = OpaqueFunction(function=bring_up, args=[[
        ('/can_bridge_node', 'configure'), ('/can_bridge_node', 'activate')], 'car.launch'])
    return recorder + [bridge, _stop_with(bridge), order]


def _stop_with(bridge):
    """Return the handler that stops the launch when the bridge's process ends."""
    from launch.event_handlers import OnProcessExit
    from launch.events import Shutdown

    def stop_the_car(event, context):
        if context.is_shutdown:  # already stopping (Ctrl-C): nothing to add
            return []
        return [EmitEvent(event=Shutdown(reason='can_bridge_node exited'))]
    return RegisterEventHandler(OnProcessExit(target_action=bridge, on_exit=stop_the_car))


def _nodes(context):
    arg = {k: LaunchConfiguration(k).perform(context) for k in ARGS}
    share = get_package_share_directory('damper_control')
    curve = arg['curve'] or os.path.join(share, 'config', 'curves',
                                         f'{arg["model"]}_vehicle_D.yaml')
    dampers = _list(arg['dampers'])
    if _is_split(share, arg['signal_map']):
        return _split_nodes(arg, curve, dampers)
    controller = LifecycleNode(
        package='damper_control', executable='controller_node', name='controller_node',
        namespace='', output='screen',
        parameters=[curve, {'mode': 'curve', 'model': arg['model'], 'dampers': dampers,
                            'damper_map': arg['damper_map'],
                            'qos': 'reliable' if arg['ecu_pace'] == 'lockstep' else 'sensor',
                            # lockstep: no wall-clock watchdog between two samples
                            **({'sensor_timeout': 10.0} if arg['ecu_pace'] == 'lockstep'
                               else {}),
                            # its first answer must reach the bridge (and the recorder):
                            # ride_height only once the current writer matched them
                            'wait_cmd_subscribers': 2 if arg['bag'] else 1,
                            'autostart': False,
                            'failsafe_on_stop': False}])
    bridge = _bridge(arg, dampers, ecu_pace=arg['ecu_pace'],
                     # lockstep: a cycle waits for its setpoint as long as the controller
                     # waits for its sample (sensor_timeout): a slow answer is no lost one
                     **({'ecu_lockstep_timeout': 10.0} if arg['ecu_pace'] == 'lockstep'
                        else {}),
                     # lockstep: the first sample waits for the controller (and the recorder)
                     wait_subscribers=2 if arg['bag'] else 1,
                     qos='reliable' if arg['ecu_pace'] == 'lockstep' else 'sensor')

    # configure the controller, then the bridge; activate the controller, then the bridge:
    # each step asked of the node's state, every call bounded (damper_control.ros.bringup;
    # launch_ros's ChangeState events wait forever for an answer a starting node can drop)
    order = OpaqueFunction(function=bring_up, args=[[
        ('/controller_node', 'configure'), ('/can_bridge_node', 'configure'),
        ('/controller_node', 'activate'), ('/can_bridge_node', 'activate')], 'car.launch'])
    recorder = []
    if arg['bag']:
        from launch_ros.actions import Node

        # what the car's chain publishes (no /clock, no body_motion: the plant node's)
        from damper_control.bag.topics import CAR_TOPICS
        recorder = [Node(package='damper_control', executable='recorder_node',
                         name='recorder_node', output='screen',
                         parameters=[{'bag': arg['bag'], 'topics': list(CAR_TOPICS),
                                      'custom_data': ['damper_control.transport=can',
                                                      'damper_control.launch=car.launch.py',
                                                      f'damper_control.model={arg["model"]}',
                                                      'damper_control.mode=curve']}])]
    # the bridge gone (its ECU simulator's road ended, or a failure): the car is stopped
    return recorder + [controller, bridge, _stop_with(bridge), order]


def generate_launch_description():
    """Declare the arguments, the two lifecycle nodes and their order."""
    return LaunchDescription(
        [DeclareLaunchArgument(k, default_value=v, description=d) for k, (v, d) in ARGS.items()]
        + [OpaqueFunction(function=_nodes)])
