"""Plant models as linear systems with semi-active dampers, and their config loading.

Every model is ``x' = A x + B_road r + B_force F`` with one damper force per damper,
``F_i = c_i v_d,i`` and ``v_d = C_vd x`` (extension positive). The damper pulls the sprung
and unsprung masses together when extending: it acts as ``-F`` on the sprung side and ``+F``
on the unsprung side. The road input ``r`` holds one height per tyre.

Models: ``quarter_car`` (paper eq. 1-3, Table 1) and ``truck`` (the 12-DOF commercial
vehicle of section IV.D, eq. 30-39, Table 5, with our geometry for the missing Table 6).
"""

from dataclasses import dataclass, field, MISSING, replace
import math
import os
import warnings

import numpy as np

from damper_control.core import damper_map as dmap, physical
from damper_control.core.curves import read_node_params
from damper_control.core.paths import config_dir, config_path
from sim_plant.road import RoadParams


@dataclass(frozen=True)
class QuarterCarParams:
    """Table 1 quarter car, SI units (kg, N/m, N s/m, s, m/s, m)."""

    sprung_mass: float
    unsprung_mass: float
    spring_stiffness: float
    tyre_stiffness: float
    c_min: float
    c_max: float
    actuator_time_constant: float = 0.0
    velocity_noise_std: float = 0.0
    position_noise_std: float = 0.0

    def __post_init__(self):
        _check_params(self, 'quarter_car', positive=(
            'sprung_mass', 'unsprung_mass', 'spring_stiffness', 'tyre_stiffness'))


_OPTIONS = ('actuator_time_constant', 'velocity_noise_std', 'position_noise_std')


def _check_params(p, section, positive, non_negative=()):
    """Validate a model's parameter dataclass; ValueError naming ``<section>.<field>``.

    Every field a finite number, ``positive`` > 0, ``non_negative`` and the sensor /
    actuator options >= 0, and ``0 <= c_min < c_max``.
    """
    for name in p.__dataclass_fields__:
        value = getattr(p, name)
        if isinstance(value, bool) or not isinstance(value, (int, float)) \
                or not math.isfinite(value):
            raise ValueError(f'{section}.{name}: expected a finite number, got {value!r}')
    for name in positive:
        if not getattr(p, name) > 0:
            raise ValueError(f'{section}.{name}: must be > 0, got {getattr(p, name)}')
    for name in tuple(non_negative) + _OPTIONS:
        if not getattr(p, name) >= 0:
            raise ValueError(f'{section}.{name}: must be >= 0, got {getattr(p, name)}')
    if not 0 <= p.c_min < p.c_max:
        raise ValueError(f'{section}.c_min, c_max: need 0 <= c_min < c_max, got '
                         f'{p.c_min}, {p.c_max}')


@dataclass(frozen=True)
class Hardware:
    """The real damper and sensors of a vehicle configuration; the defaults are the ideal.

    ``damper_map`` (:class:`~damper_control.core.damper_map.DamperMap` or None: the ideal
    ``F = c v_d``): the plant takes valve currents (A) and its force is the map at the
    effective current. ``valve``: delay, lag and slew limit of the command (current with a
    map, else coefficient). ``ride_height``: the position sensor's ADC;
    ``ride_height_velocity`` False: the sensor reports position only and the controller
    estimates v_d. ``accel_noise_std`` / ``accel_bias`` (m/s^2): the body accelerometers
    (the sprung acceleration the laws see; the comfort metric keeps the true one).
    """

    damper_map: object = None
    map_file: str = ''          # the map's file, resolved ('' without a map)
    valve: dmap.ValveParams = field(default_factory=dmap.ValveParams)
    ride_height: dmap.AdcParams = field(default_factory=dmap.AdcParams)
    ride_height_velocity: bool = True
    accel_noise_std: float = 0.0
    accel_bias: float = 0.0

    def __post_init__(self):
        for key in ('accel_noise_std', 'accel_bias'):
            if not math.isfinite(getattr(self, key)):
                raise ValueError(f'sensors.{key}: expected a finite number')
        if self.accel_noise_std < 0:
            raise ValueError(f'sensors.accel_noise_std: must be >= 0, got '
                             f'{self.accel_noise_std}')

    @property
    def ideal(self):
        """True for the paper's damper and sensors (no map, lag, delay or noise)."""
        return (self.damper_map is None and self.valve.ideal and self.ride_height.ideal
                and self.ride_height_velocity and self.accel_noise_std == 0
                and self.accel_bias == 0)


@dataclass(frozen=True)
class LinearPlant:
    """A linear plant with m semi-active dampers and r road inputs.

    Shapes: A (n, n), B_road (n, r), B_force (n, m), C_vd / C_defl / C_zs_vel / C_zu_vel
    (m, n) (relative velocity, deflection, sprung and unsprung absolute velocity at each
    damper), C_body (3, n) maps x' to body heave, roll and pitch acceleration (zero rows
    where the model lacks the axis), C_tyre (r, n) and D_tyre (r,) give the dynamic tyre
    load ``C_tyre x + D_tyre * r`` (N, compression positive).

    Road geometry, one entry per road input (r,): ``road_delays`` is the distance (m, >= 0)
    of the tyre behind the front axle, ``road_tracks`` the index of the wheel path (track)
    it rolls on; the indices are 0..n_tracks-1 (e.g. 0 left, 1 right). Tyres on one track
    see the same profile, each with its delay (:func:`sim_plant.road.build_road`).
    """

    name: str
    state_names: tuple
    damper_names: tuple
    A: np.ndarray
    B_road: np.ndarray
    B_force: np.ndarray
    C_vd: np.ndarray
    C_defl: np.ndarray
    C_zs_vel: np.ndarray
    C_zu_vel: np.ndarray
    C_body: np.ndarray
    C_tyre: np.ndarray
    D_tyre: np.ndarray
    c_min: float
    c_max: float
    road_delays: tuple = (0.0,)
    road_tracks: tuple = (0,)
    actuator_time_constant: float = 0.0
    velocity_noise_std: float = 0.0
    position_noise_std: float = 0.0
    road: RoadParams = field(default_factory=RoadParams)
    tyre_names: tuple = ()  # one per road input (r,); default tyre_0, tyre_1, ...
    hardware: Hardware = field(default_factory=Hardware)

    def __post_init__(self):
        for name in ('A', 'B_road', 'B_force', 'C_vd', 'C_defl', 'C_zs_vel', 'C_zu_vel',
                     'C_body', 'C_tyre', 'D_tyre'):
            arr = np.array(getattr(self, name), dtype=np.float64)
            arr.setflags(write=False)
            object.__setattr__(self, name, arr)
        n, m, r = self.n_states, self.n_dampers, self.n_road
        shapes = {'A': (n, n), 'B_road': (n, r), 'B_force': (n, m), 'C_vd': (m, n),
                  'C_defl': (m, n), 'C_zs_vel': (m, n), 'C_zu_vel': (m, n), 'C_body': (3, n),
                  'C_tyre': (r, n), 'D_tyre': (r,)}
        for name, shape in shapes.items():
            if getattr(self, name).shape != shape:
                raise ValueError(f'{self.name}.{name}: shape {getattr(self, name).shape}, '
                                 f'expected {shape}')
        if len(self.road_delays) != r:
            raise ValueError(f'{self.name}: {r} road inputs but {len(self.road_delays)} delays')
        if not all(math.isfinite(d) and d >= 0 for d in self.road_delays):
            raise ValueError(f'{self.name}.road_delays: expected distances >= 0 m, got '
                             f'{self.road_delays}')
        tracks = tuple(self.road_tracks)
        if len(tracks) != r or not all(isinstance(t, (int, np.integer)) and not isinstance(
                t, bool) for t in tracks) or set(tracks) != set(range(len(set(tracks)))):
            raise ValueError(f'{self.name}.road_tracks: expected {r} track indices covering '
                             f'0..n_tracks-1, got {self.road_tracks}')
        object.__setattr__(self, 'road_tracks', tuple(int(t) for t in tracks))
        names = tuple(self.tyre_names) or tuple(f'tyre_{i}' for i in range(r))
        if len(names) != r:
            raise ValueError(f'{self.name}: {r} road inputs but {len(names)} tyre names')
        object.__setattr__(self, 'tyre_names', names)
        if not self.hardware.ideal:
            for key in _OPTIONS:
                if getattr(self, key) != 0:
                    raise ValueError(f'{self.name}.{key}: must be 0 with a real damper or '
                                     'sensors (their lag and noise are in sections damper '
                                     'and sensors)')

    @property
    def n_states(self):
        """Number of states n."""
        return len(self.state_names)

    @property
    def n_dampers(self):
        """Number of semi-active dampers m."""
        return len(self.damper_names)

    @property
    def n_road(self):
        """Number of road inputs r (tyres)."""
        return self.B_road.shape[1]

    @property
    def n_tracks(self):
        """Number of distinct road tracks (wheel paths)."""
        return len(set(self.road_tracks))

    def closed_loop_A(self, c):
        """Return ``A + B_force diag(c) C_vd``, the state matrix for constant damping c (m,)."""
        c = np.broadcast_to(np.asarray(c, dtype=np.float64), (self.n_dampers,))
        return self.A + self.B_force @ (c[:, None] * self.C_vd)

    def static_state(self, r0):
        """Equilibrium state for constant road heights r0 (r,): ``-> (n,)``."""
        return np.linalg.solve(self.A, -self.B_road @ np.asarray(r0, dtype=np.float64))


def quarter_car(p, road=RoadParams()):
    """Build the 2-DOF quarter car (paper eq. 1-3) as a :class:`LinearPlant`.

    States ``[z_s, z_s', z_u, z_u']`` (sprung / unsprung displacement and velocity, m, m/s).
    """
    ms, mu, ks, kt = p.sprung_mass, p.unsprung_mass, p.spring_stiffness, p.tyre_stiffness
    A = [[0, 1, 0, 0],
         [-ks / ms, 0, ks / ms, 0],
         [0, 0, 0, 1],
         [ks / mu, 0, -(ks + kt) / mu, 0]]
    return LinearPlant(
        name='quarter_car',
        state_names=('z_s', 'z_s_dot', 'z_u', 'z_u_dot'),
        damper_names=('qc',),
        tyre_names=('qc',),
        A=A,
        B_road=[[0], [0], [0], [kt / mu]],
        B_force=[[0], [-1 / ms], [0], [1 / mu]],
        C_vd=[[0, 1, 0, -1]],
        C_defl=[[1, 0, -1, 0]],
        C_zs_vel=[[0, 1, 0, 0]],
        C_zu_vel=[[0, 0, 0, 1]],
        C_body=[[0, 1, 0, 0], [0, 0, 0, 0], [0, 0, 0, 0]],
        C_tyre=[[0, 0, -kt, 0]],
        D_tyre=[kt],
        c_min=p.c_min,
        c_max=p.c_max,
        actuator_time_constant=p.actuator_time_constant,
        velocity_noise_std=p.velocity_noise_std,
        position_noise_std=p.position_noise_std,
        road=road,
    )


@dataclass(frozen=True)
class TruckParams:
    """The 12-DOF commercial vehicle of section IV.D: Table 5 and our geometry, SI units.

    Table 5 (per wheel / per mount where the paper indexes i): wheel mass ``m_w`` (kg), tyre
    ``k_w`` (N/m), chassis mass ``m_f`` (kg) and roll / pitch inertias ``I_fxx``, ``I_fyy``
    (kg m^2), chassis suspension ``k_s`` (N/m) and passive ``c_s`` (N s/m), cabin ``m_c``,
    ``I_cxx``, ``I_cyy``, cabin mount spring ``k_c`` (N/m) and the semi-active cabin damper
    range ``c_min``..``c_max`` (N s/m).

    Geometry (m; Table 6 is missing from the paper, so these are ours, see config/truck.yaml):
    axle positions ``x_axle_1 > x_axle_2 > x_axle_3`` (front to rear, from the chassis
    centroid, x forward), wheel half-track ``y_wheel``, cabin centroid ``x_cab`` ahead of the
    chassis centroid (on the centre line), cabin mounts at ``x = +-x_mount``,
    ``y = +-y_mount`` from the cabin centroid. Plus the sensor / actuator options of the
    quarter car (s, m/s, m).
    """

    m_w: float
    k_w: float
    m_f: float
    I_fxx: float
    I_fyy: float
    k_s: float
    c_s: float
    m_c: float
    I_cxx: float
    I_cyy: float
    k_c: float
    c_min: float
    c_max: float
    x_axle_1: float
    x_axle_2: float
    x_axle_3: float
    y_wheel: float
    x_cab: float
    x_mount: float
    y_mount: float
    actuator_time_constant: float = 0.0
    velocity_noise_std: float = 0.0
    position_noise_std: float = 0.0

    def __post_init__(self):
        _check_params(self, 'truck', positive=(
            'm_w', 'k_w', 'm_f', 'I_fxx', 'I_fyy', 'k_s', 'm_c', 'I_cxx', 'I_cyy', 'k_c',
            'y_wheel', 'x_mount', 'y_mount'), non_negative=('c_s',))
        if not self.x_axle_1 > self.x_axle_2 > self.x_axle_3:
            raise ValueError(f'truck.x_axle_1, x_axle_2, x_axle_3: need front to rear, '
                             f'x_axle_1 > x_axle_2 > x_axle_3, got {self.x_axle_1}, '
                             f'{self.x_axle_2}, {self.x_axle_3}')

    @property
    def wheel_xy(self):
        """Tyre / chassis suspension points (x, y) from the chassis centroid ``-> (6, 2)``.

        Order :data:`TRUCK_WHEELS`: axle 1 left, axle 1 right, axle 2 left, ... (y left).
        """
        return np.array([(x, s * self.y_wheel) for x in (self.x_axle_1, self.x_axle_2,
                                                         self.x_axle_3) for s in (1, -1)])

    @property
    def mount_xy(self):
        """Cabin mount points (x, y) from the cabin centroid ``-> (4, 2)``, order of dampers."""
        return np.array([(sx * self.x_mount, sy * self.y_mount)
                         for sx in (1, -1) for sy in (1, -1)])


TRUCK_WHEELS = ('w1l', 'w1r', 'w2l', 'w2r', 'w3l', 'w3r')
TRUCK_DAMPERS = ('cab_fl', 'cab_fr', 'cab_rl', 'cab_rr')
TRUCK_DOFS = tuple(f'z_{w}' for w in TRUCK_WHEELS) + (
    'z_f', 'alpha_f', 'gamma_f', 'z_c', 'alpha_c', 'gamma_c')


def _point(body, x, y):
    # d(point height)/dq of a point (x, y) of body 'f' or 'c': z + alpha y - gamma x.
    row = np.zeros(len(TRUCK_DOFS))
    i = TRUCK_DOFS.index(f'z_{body}')
    row[i:i + 3] = (1.0, y, -x)
    return row


def _gram(rows, k):
    # sum_i k row_i row_i^T (n, n), summed in row order: left and right neighbours are
    # added next to each other, so mirror terms cancel exactly (no roll coupling in K, C).
    out = np.zeros((rows.shape[1], rows.shape[1]))
    for row in rows:
        out += k * np.outer(row, row)
    return out


def truck(p, road=RoadParams()):
    """Build the 12-DOF commercial vehicle (section IV.D, eq. 30-39) as a :class:`LinearPlant`.

    Convention (ISO 8855 / ROS REP 103 body axes): x forward, y left, z up, from each
    body's centroid. Roll alpha is right-handed about x (positive: left side up, right side
    down), pitch gamma right-handed about y (positive: nose down), so that a point (x, y)
    of a body is at ``z + alpha y - gamma x``, eq. 37-39 as printed. Degrees of freedom
    :data:`TRUCK_DOFS` (6 wheels ``z_w``, chassis ``z_f, alpha_f, gamma_f``, cabin
    ``z_c, alpha_c, gamma_c``; m and rad, from static equilibrium); states interleave
    displacement and velocity, ``[q_0, q_0', q_1, q_1', ...]`` (24).

    Equations: Lagrange's, from the potential and dissipation energies
    ``V = 1/2 sum_i k_w (z_wi - r_i)^2 + 1/2 sum_i k_s (z_fi - z_wi)^2
    + 1/2 sum_j k_c (z_cj - z_bj)^2`` and ``R = 1/2 sum_i c_s (z_fi' - z_wi')^2``
    (z_fi chassis point over wheel i, z_bj / z_cj chassis / cabin point of mount j), so
    ``M q'' + C q' + K q = K_r r - D^T F`` with M diagonal, K and C symmetric, and
    ``v_d = D q'`` (cabin point minus chassis point, extension positive). Deviations from the
    equations as printed:

    - eq. 30: the damping term reads ``c_si (z_wi - z_fi')``; it is ``c_si (z_wi' - z_fi')``.
    - eq. 33: with eq. 37-38 a vertical force F at x does the work ``-F x`` per unit pitch,
      so both sums of eq. 33 take the minus that eq. 36 has:
      ``I_fyy gamma_f'' = -sum_i (k_s (z_wi - z_fi) + c_s (..)) P_fxi
      + sum_j (k_c (z_bj - z_cj) + f_j) P_bxj``. As printed (plus signs) the pitch row and
      column of K would differ in sign: an unsymmetric, non-conservative coupling.
    - eq. 31-36: the paper's f_j (cabin damper force on the cabin, up positive) is ``-F_j``
      here (``F = c v_d`` acts as -F on the cabin and +F on the chassis).
    - the text after eq. 36 calls m_f the cabin mass: it is m_c; Table 5's I_fvv and I_crr
      are I_fyy and I_cxx.

    Road: one input per tyre (order :data:`TRUCK_WHEELS`), left tyres on track 0 and right
    tyres on track 1, delays = distance behind the front axle. Dampers
    :data:`TRUCK_DAMPERS` at the cabin mounts; C_zs_vel is the cabin point's velocity,
    C_zu_vel the chassis point's; C_body rows are cabin heave (m/s^2), roll and pitch
    (rad/s^2) acceleration.
    """
    nq = len(TRUCK_DOFS)
    mass = np.array([p.m_w] * 6 + [p.m_f, p.I_fxx, p.I_fyy, p.m_c, p.I_cxx, p.I_cyy])
    wheels = np.eye(nq)[:6]
    chassis_pts = np.array([_point('f', x, y) for x, y in p.wheel_xy])
    cab_pts = np.array([_point('c', x, y) for x, y in p.mount_xy])
    base_pts = np.array([_point('f', x + p.x_cab, y) for x, y in p.mount_xy])
    susp = chassis_pts - wheels           # chassis suspension deflection rows (6, nq)
    mounts = cab_pts - base_pts           # cabin mount deflection rows D (4, nq)
    K = _gram(wheels, p.k_w) + _gram(susp, p.k_s) + _gram(mounts, p.k_c)
    C = _gram(susp, p.c_s)
    n = 2 * nq
    pos, vel = slice(0, n, 2), slice(1, n, 2)
    A = np.zeros((n, n))
    A[pos, vel] = np.eye(nq)
    A[vel, pos] = -K / mass[:, None]
    A[vel, vel] = -C / mass[:, None]
    B_road = np.zeros((n, 6))
    B_road[vel] = p.k_w * wheels.T / mass[:, None]
    B_force = np.zeros((n, 4))
    B_force[vel] = -mounts.T / mass[:, None]

    def on(rows, sl):
        out = np.zeros((rows.shape[0], n))
        out[:, sl] = rows
        return out
    body = np.zeros((3, n))
    for row, dof in enumerate(('z_c', 'alpha_c', 'gamma_c')):
        body[row, 2 * TRUCK_DOFS.index(dof) + 1] = 1.0
    return LinearPlant(
        name='truck',
        state_names=tuple(f'{d}{suffix}' for d in TRUCK_DOFS for suffix in ('', '_dot')),
        damper_names=TRUCK_DAMPERS,
        tyre_names=TRUCK_WHEELS,
        A=A,
        B_road=B_road,
        B_force=B_force,
        C_vd=on(mounts, vel),
        C_defl=on(mounts, pos),
        C_zs_vel=on(cab_pts, vel),
        C_zu_vel=on(base_pts, vel),
        C_body=body,
        C_tyre=on(-p.k_w * wheels, pos),
        D_tyre=np.full(6, p.k_w),
        c_min=p.c_min,
        c_max=p.c_max,
        road_delays=tuple(float(p.x_axle_1 - x) for x, _ in p.wheel_xy),
        road_tracks=tuple(0 if y > 0 else 1 for _, y in p.wheel_xy),
        actuator_time_constant=p.actuator_time_constant,
        velocity_noise_std=p.velocity_noise_std,
        position_noise_std=p.position_noise_std,
        road=road,
    )


_BUILDERS = {'quarter_car': (QuarterCarParams, quarter_car), 'truck': (TruckParams, truck)}
MODELS = tuple(_BUILDERS)


def model_config_path(model):
    """Path of a model's config file under config/."""
    if model not in MODELS:
        raise ValueError(f'model {model!r}: expected one of {list(MODELS)}')
    return config_path(f'{model}.yaml')


# The optional sections of a vehicle configuration (config/<model>_vehicle.yaml) and their
# defaults: all off is the ideal damper and sensors of the paper.
HARDWARE_DEFAULTS = {
    'damper': {'map': '', 'valve_time_constant': 0.0, 'command_delay': 0,
               'slew_limit': math.inf},
    'sensors': {'ride_height_velocity': True, 'adc_bits': 0, 'adc_lo': -0.1, 'adc_hi': 0.1,
                'position_noise_std': 0.0, 'position_bias': 0.0, 'sample_period': 1,
                'accel_noise_std': 0.0, 'accel_bias': 0.0},
}


def load_hardware(params, path):
    """Build the :class:`Hardware` of a plant parameter mapping (sections damper, sensors).

    ``damper.map`` is a file under config/ (e.g. ``dampers/quarter_car_cdc.yaml``), an
    absolute path or '' (ideal). ValueError naming ``<section>.<name>`` otherwise.
    """
    values = {}
    for section, defaults in HARDWARE_DEFAULTS.items():
        given = params.get(section, {})
        if not isinstance(given, dict):
            raise ValueError(f'{path}: section {section}: expected a mapping')
        unknown = sorted(set(given) - set(defaults))
        if unknown:
            raise ValueError(f'{path}: {section}: unknown parameters {unknown} (known: '
                             f'{sorted(defaults)})')
        for key, default in defaults.items():
            val = given.get(key, default)
            if isinstance(default, bool) and val in (0, 1):
                val = bool(val)  # --set passes numbers: 0 / 1 for false / true
            ok = isinstance(val, str) if isinstance(default, str) else (
                isinstance(val, bool) if isinstance(default, bool) else
                isinstance(val, (int, float)) and not isinstance(val, bool))
            if not ok:
                raise ValueError(f'{path}: {section}.{key}: expected a '
                                 f'{type(default).__name__}, got {val!r}')
            values[f'{section}.{key}'] = val
    try:
        mp = None
        name = values['damper.map']
        file = ''
        if name:
            file = name if os.path.isabs(name) else os.path.join(config_dir(), name)
            if not os.path.isfile(file):
                raise ValueError(f'damper.map: file not found: {file}')
            mp = dmap.load_map(file)
        valve = dmap.ValveParams(values['damper.valve_time_constant'],
                                 values['damper.command_delay'], values['damper.slew_limit'])
        adc = dmap.AdcParams(values['sensors.adc_bits'], values['sensors.adc_lo'],
                             values['sensors.adc_hi'], values['sensors.position_noise_std'],
                             values['sensors.position_bias'], values['sensors.sample_period'])
        return Hardware(mp, file, valve, adc, values['sensors.ride_height_velocity'],
                        float(values['sensors.accel_noise_std']),
                        float(values['sensors.accel_bias']))
    except ValueError as exc:
        raise ValueError(f'{path}: {exc}') from None


def load_plant(model='quarter_car', path=None, overrides=None, allow_implausible=False):
    """Build a model from its config file (``config/<model>.yaml`` unless path is given).

    Every physical value is checked against :data:`damper_control.core.physical.RANGES`:
    an impossible one is a ValueError, so is an implausible one unless
    ``allow_implausible`` (then an :class:`~damper_control.core.physical.ImplausibleWarning`).

    Returns ``(plant, dt)``. ``overrides`` maps dotted parameter names (e.g.
    ``'quarter_car.actuator_time_constant'``, ``'damper.valve_time_constant'``) to values.
    The file may be a vehicle configuration with the sections of :data:`HARDWARE_DEFAULTS`
    (:func:`load_hardware`); an override of one of those may name a parameter the file
    leaves at its default.
    """
    path = path or model_config_path(model)
    params = read_plant_params(os.fspath(path))
    for section in HARDWARE_DEFAULTS:
        if section in params and not isinstance(params[section], dict):
            raise ValueError(f'{path}: section {section}: expected a mapping')
        if any(k.partition('.')[0] == section for k in (overrides or {})):
            params[section] = dict(HARDWARE_DEFAULTS[section], **params.get(section, {}))
    for key, value in (overrides or {}).items():
        section, _, name = key.partition('.')
        if not name or not isinstance(params.get(section), dict):
            raise ValueError(f'override {key!r}: unknown parameter section')
        if name not in params[section]:
            raise ValueError(f'override {key!r}: {section} has no parameter {name!r} '
                             f'(known: {sorted(params[section])})')
        params[section] = dict(params[section], **{name: value})
    if params.get('model', model) != model:
        raise ValueError(f'{path}: model is {params.get("model")!r}, expected {model!r}')
    hardware = load_hardware(params, path)
    road = RoadParams(**_section(params, 'road', path))
    params_cls, build = _BUILDERS[model]
    section = _section(params, model, path)
    missing = [f.name for f in params_cls.__dataclass_fields__.values()
               if f.name not in section and f.default is MISSING]
    unknown = sorted(set(section) - set(params_cls.__dataclass_fields__))
    if missing or unknown:
        raise ValueError(f'{path}: {model}: missing parameters {missing}, unknown {unknown}')
    plant = build(params_cls(**section), road)
    if hardware.damper_map is not None:
        dmap.check_reach(hardware.damper_map, plant.c_min, plant.c_max, f'{path}: damper.map')
    if not hardware.ideal:
        plant = replace(plant, hardware=hardware)
    dt = float(params.get('dt', 0.001))
    if not dt > 0:
        raise ValueError(f'{path}: dt must be > 0, got {dt}')
    # After the models' own checks (types, signs): the two tiers of core/physical.py.
    flat = {f'{sec}.{k}': v for sec in (model, 'road') + tuple(HARDWARE_DEFAULTS)
            if isinstance(params.get(sec), dict) for k, v in params[sec].items()}
    flat['dt'] = dt
    for text in physical.check(flat, allow_implausible, str(path)):
        warnings.warn(physical.ImplausibleWarning(text), stacklevel=2)
    return plant, dt


def read_plant_params(path):
    """Return the plant_node parameters of a file; ``base: FILE`` takes another's first.

    A vehicle configuration names the model file it extends (``base: quarter_car.yaml``,
    under config/ or absolute) and overrides or adds single values section by section, so
    that the model's parameters are written down once.
    """
    params = dict(read_node_params(path, 'plant_node'))
    base = params.pop('base', None)
    if base is None:
        return params
    if not isinstance(base, str) or not base:
        raise ValueError(f'{path}: base: expected a file name, got {base!r}')
    file = base if os.path.isabs(base) else os.path.join(config_dir(), base)
    if not os.path.isfile(file):
        raise ValueError(f'{path}: base: file not found: {file}')
    if os.path.abspath(file) == os.path.abspath(path):
        raise ValueError(f'{path}: base: a file cannot extend itself')
    merged = read_plant_params(file)
    for key, value in params.items():
        if isinstance(value, dict) and isinstance(merged.get(key), dict):
            merged[key] = dict(merged[key], **value)
        else:
            merged[key] = value
    return merged


def _section(params, name, path):
    sec = params.get(name)
    if not isinstance(sec, dict):
        raise ValueError(f'{path}: section {name} missing')
    try:
        return {k: float(v) for k, v in sec.items()}
    except (TypeError, ValueError) as exc:
        raise ValueError(f'{path}: {name}: {exc}') from None


def invariant_frequencies(plant):
    """Invariant points of the quarter car (Hedrick & Butsuen), Hz: ``-> {name: f}``.

    With an undamped tyre no damper law changes the body acceleration at the wheel-hop
    frequency ``sqrt(k_t / m_u)`` nor the travel at ``sqrt(k_t / (m_s + m_u))``. Empty for
    another model (the truck's cabin has no such pair).
    """
    if plant.name != 'quarter_car':
        return {}
    ms, mu = -1.0 / plant.B_force[1, 0], 1.0 / plant.B_force[3, 0]
    kt = float(plant.D_tyre[0])
    return {'body accel. invariant': math.sqrt(kt / mu) / (2 * math.pi),
            'travel invariant': math.sqrt(kt / (ms + mu)) / (2 * math.pi)}
