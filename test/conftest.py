"""Test session setup (DDS isolation, the ament prefix) and the shared rigs of every layer.

The test folders mirror the package folders: core, bag, plant (sim_plant), tools, optim,
ros, cli; the top level holds what spans them (layers, docs, the colcon build).
"""

import json
import os
from pathlib import Path
import signal
import subprocess
import sys
import time

import pytest

# A unique DDS domain per test run (CI sets one; a developer's run picks from its pid).
os.environ.setdefault('ROS_DOMAIN_ID', str(5 + os.getpid() % 90))
os.environ.setdefault('ROS_AUTOMATIC_DISCOVERY_RANGE', 'LOCALHOST')
os.environ.setdefault('AMENT_PREFIX_PATH', sys.prefix)


# ---------------------------------------------------------------- shared process rigs
# Used by the node, recorder and transport tests (a fixture each, so that a test names the
# rig it uses). Nothing here imports rclpy at collection time: the ROS-free tests run
# without it.

ROOT = Path(__file__).resolve().parents[1]

# The slow tier (`make test-fast` leaves it out, `make test` and CI run it): whole folders
# and files that start DDS processes, colcon builds or launch trees; single slow tests
# elsewhere carry @pytest.mark.slow themselves.
SLOW_PATHS = ('ros', 'test_colcon_build.py')


def pytest_collection_modifyitems(config, items):
    """Mark every test under a :data:`SLOW_PATHS` entry ``slow``."""
    here = Path(__file__).resolve().parent
    for item in items:
        rel = Path(str(item.fspath)).resolve().relative_to(here)
        if rel.parts and rel.parts[0] in SLOW_PATHS:
            item.add_marker(pytest.mark.slow)


def pids_on_domain(domain):
    """Return ``[(pid, cmdline)]`` of python processes (not this one) with that domain id."""
    pids = []
    for d in Path('/proc').iterdir():
        if not d.name.isdigit() or int(d.name) == os.getpid():
            continue
        try:
            cmd = (d / 'cmdline').read_bytes()
            env = (d / 'environ').read_bytes()
        except OSError:
            continue
        if b'python' in cmd and f'ROS_DOMAIN_ID={domain}\0'.encode() in env:
            pids.append((int(d.name), cmd.replace(b'\0', b' ').decode(errors='replace')))
    return pids


def live_children(pid=None):
    """Return the pids of live (not zombie) child processes of ``pid`` (default: this one)."""
    pid = os.getpid() if pid is None else pid
    out = []
    for d in Path('/proc').iterdir():
        if not d.name.isdigit():
            continue
        try:
            fields = (d / 'stat').read_text().rsplit(')', 1)[1].split()
        except (OSError, IndexError):
            continue
        if int(fields[1]) == pid and fields[0] != 'Z':
            out.append(int(d.name))
    return out


def environ_of(pid):
    """Return a process's environment as a dict ({} once it is gone)."""
    try:
        raw = (Path('/proc') / str(pid) / 'environ').read_bytes()
    except OSError:
        return {}
    return dict(item.split('=', 1) for item in raw.decode(errors='replace').split('\0')
                if '=' in item)


@pytest.fixture
def proc_scan():
    """Give the /proc scans: ``proc_scan.domain(d)``, ``.children()``, ``.environ(pid)``."""
    class Scan:
        domain = staticmethod(pids_on_domain)
        children = staticmethod(live_children)
        environ = staticmethod(environ_of)

        @staticmethod
        def settled(domain, timeout=5.0):
            """Wait (bounded) until no process of ours holds ``domain``; return the rest."""
            end = time.monotonic() + timeout
            while pids_on_domain(domain) and time.monotonic() < end:
                time.sleep(0.1)
            return pids_on_domain(domain)
    return Scan


# Publishes /suspension/ride_height at ``rate`` Hz for ``seconds`` (stamps k ms, velocity
# 0.001 k), prints 'started' once a reader is matched and the count at the end.
FEEDER = '''
import sys, time
import rclpy
from sensor_msgs.msg import JointState
from damper_control.ros import msgs as ros_msgs
rate, seconds = float(sys.argv[1]), float(sys.argv[2])
rclpy.init()
node = rclpy.create_node('feeder', start_parameter_services=False)
pub = node.create_publisher(JointState, ros_msgs.TOPIC_RIDE_HEIGHT,
                            ros_msgs.qos_profile('reliable'))
lay = ros_msgs.JointLayout(('qc',))
end = time.monotonic() + 30
while pub.get_subscription_count() < 1 and time.monotonic() < end:
    time.sleep(0.01)
print('started', flush=True)
t0 = time.perf_counter()
k = 0
while time.perf_counter() - t0 < seconds:
    while k <= (time.perf_counter() - t0) * rate:
        pub.publish(lay.encode(k * 1000000, [0.0], [0.001 * k]))
        k += 1
    time.sleep(0.0005)
pub.wait_for_all_acked(rclpy.duration.Duration(seconds=5))
print(k, flush=True)
'''


class Launcher:
    """Processes on one free DDS domain of their own (node modules or python snippets)."""

    def __init__(self):
        from damper_control.ros.transport import pick_domain_id
        self.domain = pick_domain_id()
        self.env = dict(os.environ, PYTHONPATH=str(ROOT), ROS_DOMAIN_ID=str(self.domain),
                        ROS_AUTOMATIC_DISCOVERY_RANGE='LOCALHOST', PYTHONUNBUFFERED='1')
        self.env.setdefault('AMENT_PREFIX_PATH', sys.prefix)
        self.procs = []

    def _popen(self, argv):
        # A runner started in the background ignores SIGINT and a child would inherit
        # SIG_IGN: give every child the default disposition.
        p = subprocess.Popen(argv, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                             env=self.env, stdin=subprocess.DEVNULL,
                             preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
        self.procs.append(p)
        return p

    def node(self, module, *ros_args):
        """Start a node module of damper_control.ros with ``--ros-args -p`` for each item."""
        argv = [sys.executable, '-m', f'damper_control.ros.{module}']
        if ros_args:
            argv += ['--ros-args'] + [a for kv in ros_args for a in ('-p', kv)]
        return self._popen(argv)

    def feeder(self, rate=1000.0, seconds=1.0):
        """Start the FEEDER snippet (ride_height at rate Hz); return once a reader matched."""
        p = self._popen([sys.executable, '-c', FEEDER, str(rate), str(seconds)])
        assert p.stdout.readline().strip() == 'started'
        return p

    @staticmethod
    def status(proc, event, timeout=120.0):
        """Read JSON status lines of ``proc`` until one of ``event``; return it (bounded)."""
        end = time.monotonic() + timeout
        while time.monotonic() < end:
            line = proc.stdout.readline()
            if not line:
                raise AssertionError(f'process ended before {event!r}: {proc.stderr.read()}')
            try:
                ev = json.loads(line)
            except ValueError:
                continue
            if ev.get('event') == event:
                return ev
        raise AssertionError(f'no {event!r} line within {timeout} s')

    def close(self):
        for p in self.procs:
            if p.poll() is None:
                p.kill()
            p.wait()
            for f in (p.stdout, p.stderr):
                f.close()


@pytest.fixture
def launcher():
    """Give a :class:`Launcher`; every process it started is killed at the end of the test."""
    pytest.importorskip('rclpy')
    rig = Launcher()
    yield rig
    rig.close()


class NodeRig:
    """A node under test and a peer node (the test's side) in one context and executor.

    ``make_node(context) -> Node`` builds the node under test; if it raises, the context is
    shut down before the error goes on. The peer ``peer_name`` carries the test's
    publishers, subscriptions and clients (a subclass adds them after this constructor).
    """

    def __init__(self, make_node, peer_name):
        import rclpy
        from rclpy.executors import SingleThreadedExecutor
        self.ctx = rclpy.Context()
        rclpy.init(context=self.ctx)
        try:
            self.node = make_node(self.ctx)
        except Exception:
            rclpy.shutdown(context=self.ctx)
            raise
        self.peer = rclpy.create_node(peer_name, context=self.ctx)
        self.ex = SingleThreadedExecutor(context=self.ctx)
        self.ex.add_node(self.node)
        self.ex.add_node(self.peer)

    def spin_until(self, cond, timeout=10.0, period=0.05):
        """Spin both nodes until ``cond()`` holds; AssertionError after ``timeout`` s."""
        end = time.monotonic() + timeout
        while not cond():
            assert time.monotonic() < end, 'timed out waiting'
            self.ex.spin_once(timeout_sec=period)

    def close(self):
        """Destroy both nodes and shut the context down."""
        import rclpy
        self.ex.shutdown()
        self.node.destroy_node()
        self.peer.destroy_node()
        rclpy.shutdown(context=self.ctx)


class ParamProbe:
    """Reads and sets the parameters of remote nodes through their parameter services."""

    def __init__(self, domain_id=None, context=None, executor=None):
        import rclpy
        from rclpy.executors import SingleThreadedExecutor
        self._own = context is None
        self.ctx = context or rclpy.Context()
        if self._own:
            rclpy.init(context=self.ctx, domain_id=domain_id)
        self.node = rclpy.create_node('param_probe', context=self.ctx,
                                      start_parameter_services=False)
        self.ex = executor or SingleThreadedExecutor(context=self.ctx)
        self.ex.add_node(self.node)
        self._clients = {}

    def _client(self, remote, timeout):
        from rclpy.parameter_client import AsyncParameterClient
        if remote not in self._clients:
            self._clients[remote] = AsyncParameterClient(self.node, remote)
        c = self._clients[remote]
        end = time.monotonic() + timeout
        while not c.services_are_ready():
            assert time.monotonic() < end, f'{remote}: parameter services not found'
            self.ex.spin_once(timeout_sec=0.05)
        return c

    def _wait(self, future, timeout):
        end = time.monotonic() + timeout
        while not future.done():
            assert time.monotonic() < end, 'parameter service did not answer'
            self.ex.spin_once(timeout_sec=0.05)
        return future.result()

    def ask(self, call, timeout=10.0, answer_timeout=2.0):
        """Return the answer of an idempotent request ``call() -> Future``, asked again if lost.

        A server that has just started can drop its first answers: rmw_fastrtps waits only
        100 ms for the answer's writer to match the caller's reader (the reason of
        damper_control.ros.bringup). A read asked again changes nothing, so it is.
        """
        end = time.monotonic() + timeout
        while True:
            future = call()
            late = min(time.monotonic() + answer_timeout, end)
            while not future.done() and time.monotonic() < late:
                self.ex.spin_once(timeout_sec=0.05)
            if future.done():
                return future.result()
            assert time.monotonic() < end, 'the service did not answer'

    def get(self, remote, names, timeout=10.0):
        """Return ``{name: python value}`` (arrays as array.array, as rclpy gives them)."""
        from rclpy.parameter import parameter_value_to_python
        c = self._client(remote, timeout)
        res = self.ask(lambda: c.get_parameters(list(names)), timeout)
        return {n: parameter_value_to_python(v) for n, v in zip(names, res.values)}

    def names(self, remote, timeout=10.0):
        """Return every parameter name of a node."""
        c = self._client(remote, timeout)
        return list(self.ask(c.list_parameters, timeout).result.names)

    def describe(self, remote, names, timeout=10.0):
        """Return ``{name: ParameterDescriptor}``."""
        c = self._client(remote, timeout)
        res = self.ask(lambda: c.describe_parameters(list(names)), timeout)
        return {d.name: d for d in res.descriptors}

    def set(self, remote, params, timeout=10.0):
        """Set ``[rclpy.parameter.Parameter]`` one by one; return the SetParametersResults."""
        res = self._wait(self._client(remote, timeout).set_parameters(params), timeout)
        return list(res.results)

    def node_names(self, expect=(), timeout=10.0):
        """Names of the nodes visible on the domain (the probe itself excluded).

        Discovery is asynchronous: with ``expect``, spin (bounded by ``timeout``) until
        every expected name is in the graph, then return what is there.
        """
        end = time.monotonic() + timeout
        while True:
            names = sorted(n for n in self.node.get_node_names() if n != 'param_probe')
            if set(expect) <= set(names) or time.monotonic() > end:
                return names
            self.ex.spin_once(timeout_sec=0.05)

    def close(self):
        self.ex.remove_node(self.node)
        self.node.destroy_node()
        if self._own:
            self.ex.shutdown()
            import rclpy
            rclpy.shutdown(context=self.ctx)


@pytest.fixture
def param_probe():
    """Make :class:`ParamProbe` objects (keywords as its constructor); all closed after."""
    pytest.importorskip('rclpy')
    made = []

    def make(**kwargs):
        made.append(ParamProbe(**kwargs))
        return made[-1]
    yield make
    for p in made:
        p.close()
