"""Plant models as linear systems with semi-active dampers, and their config loading.

Every model is ``x' = A x + B_road r + B_force F`` with one damper force per damper,
``F_i = c_i v_d,i`` and ``v_d = C_vd x`` (extension positive). The damper pulls the sprung
and unsprung masses together when extending: it acts as ``-F`` on the sprung side and ``+F``
on the unsprung side. The road input ``r`` holds one height per tyre.
"""

from dataclasses import dataclass, field
import os

import numpy as np

from damper_control.curves import read_node_params
from damper_control.paths import config_path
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
        for name in ('sprung_mass', 'unsprung_mass', 'spring_stiffness', 'tyre_stiffness'):
            if not getattr(self, name) > 0:
                raise ValueError(f'quarter_car.{name}: must be > 0, got {getattr(self, name)}')
        if not 0 <= self.c_min < self.c_max:
            raise ValueError(f'quarter_car.c_min, c_max: need 0 <= c_min < c_max, got '
                             f'{self.c_min}, {self.c_max}')
        for name in ('actuator_time_constant', 'velocity_noise_std', 'position_noise_std'):
            if not getattr(self, name) >= 0:
                raise ValueError(f'quarter_car.{name}: must be >= 0, got {getattr(self, name)}')


@dataclass(frozen=True)
class LinearPlant:
    """A linear plant with m semi-active dampers and r road inputs.

    Shapes: A (n, n), B_road (n, r), B_force (n, m), C_vd / C_defl / C_zs_vel / C_zu_vel
    (m, n) (relative velocity, deflection, sprung and unsprung absolute velocity at each
    damper), C_body (3, n) maps x' to body heave, roll and pitch acceleration (zero rows
    where the model lacks the axis), C_tyre (r, n) and D_tyre (r,) give the dynamic tyre
    load ``C_tyre x + D_tyre * r`` (N, compression positive).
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
    actuator_time_constant: float = 0.0
    velocity_noise_std: float = 0.0
    position_noise_std: float = 0.0
    road: RoadParams = field(default_factory=RoadParams)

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


MODELS = ('quarter_car',)


def model_config_path(model):
    """Path of a model's config file under config/."""
    if model not in MODELS:
        raise ValueError(f'model {model!r}: expected one of {list(MODELS)}')
    return config_path(f'{model}.yaml')


def load_plant(model='quarter_car', path=None, overrides=None):
    """Build a model from its config file (``config/<model>.yaml`` unless path is given).

    Returns ``(plant, dt)``. ``overrides`` maps dotted parameter names (e.g.
    ``'quarter_car.actuator_time_constant'``) to values.
    """
    path = path or model_config_path(model)
    params = dict(read_node_params(os.fspath(path), 'plant_node'))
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
    road = RoadParams(**_section(params, 'road', path))
    if model == 'quarter_car':
        qc = QuarterCarParams(**_section(params, 'quarter_car', path))
        plant = quarter_car(qc, road)
    dt = float(params.get('dt', 0.001))
    if not dt > 0:
        raise ValueError(f'{path}: dt must be > 0, got {dt}')
    return plant, dt


def _section(params, name, path):
    sec = params.get(name)
    if not isinstance(sec, dict):
        raise ValueError(f'{path}: section {name} missing')
    try:
        return {k: float(v) for k, v in sec.items()}
    except (TypeError, ValueError) as exc:
        raise ValueError(f'{path}: {name}: {exc}') from None
