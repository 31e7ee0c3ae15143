"""The closed loop for ROS installs: plant_node, controller_node and recorder_node.

    ros2 launch damper_control closed_loop.launch.py [pace:=lockstep] [mode:=curve]
        [curve:=<params file>] [road_grade:=D] [speed_kmh:=50.0] [duration:=50.0]
        [seed:=1] [bag:=runs/closed_loop] [passive_c:=1250.0] [lifecycle:=false]

``lifecycle:=true`` starts the controller unconfigured (``autostart:=false``) and drives
its transitions from the launch: configure at start, activate once the configuration
reached inactive (the way a lifecycle manager brings a safety-relevant node up). A later
``ros2 lifecycle set /controller_node deactivate`` leaves it inactive (failsafe_c once).

The same nodes and parameters as ``run_scenario --transport ros`` gives them
(:func:`damper_control.ros.transport.node_parameters`): lockstep subscriptions are reliable,
every history RUN_DEPTH deep (a recorder that falls behind loses nothing), the controller
runs on simulation time, the plant waits for the controller and the recorder before its
first sample, and the launch ends when the plant has played the whole duration (the
recorder then finalizes the bag on SIGINT).
Choose a free ROS_DOMAIN_ID and ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST yourself.
"""

from launch import LaunchDescription
from launch.actions import DeclareLaunchArgument, EmitEvent, OpaqueFunction
from launch.actions import RegisterEventHandler
from launch.event_handlers import OnProcessExit
from launch.events import Shutdown
from launch.substitutions import LaunchConfiguration
from launch_ros.actions import Node

ARGS = {
    'pace': ('lockstep', 'lockstep or realtime'),
    'mode': ('curve', 'curve, passive, skyhook, add, sh_add, groundhook'),
    'curve': ('', 'curve parameter file (default: config/curves/quarter_car_D.yaml)'),
    'passive_c': ('1250.0', 'damping of mode passive, N s/m'),
    'model': ('quarter_car', 'vehicle model of config/'),
    'road_grade': ('D', 'ISO 8608 road class'),
    'speed_kmh': ('50.0', 'vehicle speed, km/h'),
    'duration': ('50.0', 'simulated time, s'),
    'seed': ('1', 'road seed'),
    'bag': ('runs/closed_loop', 'bag directory (must not exist or be empty)'),
    'lifecycle': ('false', 'true: the launch configures and activates the controller'),
}


def _nodes(context):
    from damper_control.ros.transport import node_parameters
    from sim_plant.scenario import load_scenario_plant, Scenario
    arg = {k: LaunchConfiguration(k).perform(context) for k in ARGS}
    mode = arg['mode']
    # The scenario of the launch's arguments: one copy of the nodes' parameters, the ones
    # run_scenario --transport ros gives them (histories deep enough for a slow recorder).
    scn = Scenario(model=arg['model'], strategy=mode,
                   passive_c=float(arg['passive_c']) if mode == 'passive' else None,
                   curve=(arg['curve'] or None) if mode == 'curve' else None,
                   road_grade=arg['road_grade'], speed_kmh=float(arg['speed_kmh']),
                   duration=float(arg['duration']), seed=int(arg['seed']))
    plant_model, scn = load_scenario_plant(scn)
    plant_p, ctrl_p, rec_p, _ = node_parameters(scn, plant_model, arg['pace'], arg['bag'])
    plant_p['progress_interval'] = 0.0  # no status lines on the launch's screen
    rec_p['custom_data'] = rec_p['custom_data'] + [
        f'damper_control.mode={mode}', 'damper_control.launch=closed_loop.launch.py']
    plant = Node(package='damper_control', executable='plant_node', name='plant_node',
                 output='screen', parameters=[plant_p])
    before, after = [], []
    if arg['lifecycle'] == 'true':
        controller, before, after = _managed_controller([ctrl_p])
    else:
        controller = Node(
            package='damper_control', executable='controller_node', name='controller_node',
            output='screen', parameters=[ctrl_p])
    recorder = Node(package='damper_control', executable='recorder_node',
                    name='recorder_node', output='screen', parameters=[rec_p])
    end = RegisterEventHandler(OnProcessExit(
        target_action=plant,
        on_exit=[EmitEvent(event=Shutdown(reason='plant_node finished the run'))]))
    return before + [recorder, controller] + after + [plant, end]


def _managed_controller(params):
    """-> (the controller as a lifecycle node, actions before it, actions after it).

    After it: configure, then activate, each asked of the node's state with every call
    bounded (damper_control.ros.bringup: launch_ros's ChangeState event waits forever for an
    answer that a node just started can drop). Run once: a later ``ros2 lifecycle set ...
    deactivate`` leaves it inactive.
    """
    from launch_ros.actions import LifecycleNode

    from damper_control.ros.bringup import bring_up
    node = LifecycleNode(package='damper_control', executable='controller_node',
                         name='controller_node', namespace='', output='screen',
                         parameters=params + [{'autostart': False}])
    order = OpaqueFunction(function=bring_up, args=[[
        ('/controller_node', 'configure'), ('/controller_node', 'activate')],
        'closed_loop.launch'])
    return node, [], [order]


def generate_launch_description():
    """Declare the arguments and the three nodes."""
    return LaunchDescription(
        [DeclareLaunchArgument(k, default_value=v, description=d) for k, (v, d) in ARGS.items()]
        + [OpaqueFunction(function=_nodes)])
