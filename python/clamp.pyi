"""clamp: importance-weighted skill learning from demonstrations (CLAMP).

Learn a Gaussian trajectory prior from demonstrations recorded in cluttered rooms and
reproduce the skill in new rooms by MAP inference, for a point in task space or a whole
robot arm. The same code as the ``clamp`` command line runs underneath: the same inputs
give the same numbers. Plugins are named as on the command line, as a word
``"NAME:key=value,..."`` or a dict ``{"name": NAME, key: value}``; ``plugins()`` lists them.
"""

import os
from typing import Any, Dict, List, Optional, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt

__version__: str

ArrayLike = npt.ArrayLike
PathLike = Union[str, os.PathLike]
Plugin = Union[str, Dict[str, Any]]
"""A plugin: ``"NAME:key=value,..."`` (a list inside a value separated by ``;``) or a dict
``{"name": NAME, key: value, ...}``."""
Demo = Union[PathLike, Tuple[ArrayLike, ArrayLike], Tuple[ArrayLike, ArrayLike, Optional[ArrayLike]]]
"""A demonstration: the path of a demonstration CSV, or ``(times (T,), positions (T, d))``,
optionally with ``velocities (T, d)``."""
SceneLike = Union["Scene", Sequence["Obstacle"], PathLike, None]
"""A scene: a ``Scene``, a list of obstacles, the path of a scene TOML file, or ``None``
(an empty room)."""

class InputError(ValueError):
    """Bad input; the message is the command line's (it names where and what was expected)."""

class NumericalError(RuntimeError):
    """A numerical failure that is not the input's fault."""

class Obstacle:
    """An obstacle placed in the world (the base of Box, Sphere, Cylinder, Capsule)."""
    @property
    def shape(self) -> str: ...
    @property
    def position(self) -> List[float]: ...
    @property
    def rpy(self) -> List[float]: ...
    @property
    def name(self) -> Optional[str]: ...

class Box(Obstacle):
    """A box of full edge lengths ``size`` (m) centred at ``position``, turned by ``rpy`` (rad)."""
    def __init__(self, size: ArrayLike, position: ArrayLike, rpy: Optional[ArrayLike] = None, name: Optional[str] = None) -> None: ...

class Sphere(Obstacle):
    """A ball of ``radius`` (m) centred at ``position``."""
    def __init__(self, radius: float, position: ArrayLike, name: Optional[str] = None) -> None: ...

class Cylinder(Obstacle):
    """A cylinder of ``radius`` and full ``length`` along its local z axis (m)."""
    def __init__(self, radius: float, length: float, position: ArrayLike, rpy: Optional[ArrayLike] = None, name: Optional[str] = None) -> None: ...

class Capsule(Obstacle):
    """A segment of ``length`` along its local z axis swept by a ball of ``radius`` (m)."""
    def __init__(self, radius: float, length: float, position: ArrayLike, rpy: Optional[ArrayLike] = None, name: Optional[str] = None) -> None: ...

class Scene:
    """A room: a list of obstacles (``Scene()`` is an empty room)."""
    def __init__(self, obstacles: Optional[Sequence[Obstacle]] = None) -> None: ...
    @staticmethod
    def load(path: PathLike) -> "Scene":
        """Read a scene TOML file (``[[obstacle]]`` tables)."""
    @staticmethod
    def from_toml(text: str, origin: str = "scene") -> "Scene":
        """Parse scene TOML text; ``origin`` names it in errors."""
    def to_toml(self) -> str:
        """The scene as a scene file holds it."""
    def save(self, path: PathLike) -> None:
        """Write the scene TOML file."""
    @property
    def obstacles(self) -> List[Obstacle]: ...
    def distance(self, points: ArrayLike) -> np.ndarray:
        """Signed distance (m, negative inside) of each point of a ``(k, 3)`` array."""
    def __len__(self) -> int: ...

class Prior:
    """A Gaussian trajectory prior over ``N + 1`` states ``[positions, velocities]``."""
    @staticmethod
    def load(path: PathLike) -> "Prior":
        """Read a prior JSON file (the format ``clamp learn -o`` writes)."""
    @staticmethod
    def from_json(text: str, origin: str = "prior") -> "Prior":
        """Parse prior JSON text."""
    def to_json(self) -> str:
        """The prior JSON, exactly as ``clamp learn`` writes it."""
    def save(self, path: PathLike) -> None:
        """Write the prior JSON file."""
    @property
    def names(self) -> List[str]: ...
    @property
    def times(self) -> np.ndarray:
        """``(N + 1,)`` times (s)."""
    @property
    def steps(self) -> int: ...
    @property
    def state_dim(self) -> int: ...
    @property
    def initial_mean(self) -> np.ndarray:
        """``(D,)``."""
    @property
    def initial_cov(self) -> np.ndarray:
        """``(D, D)``."""
    @property
    def mean(self) -> np.ndarray:
        """``(N + 1, D)`` mean of every state."""
    @property
    def covariances(self) -> np.ndarray:
        """``(N + 1, D, D)`` covariance of every state."""
    @property
    def transitions(self) -> Dict[str, np.ndarray]:
        """``{"phi": (N, D, D), "u": (N, D), "q": (N, D, D)}``: ``x_{i+1} = phi x_i + u + w``, ``w ~ N(0, q)``."""
    def sample(self, n: int, seed: int = 0, start: Optional[ArrayLike] = None) -> np.ndarray:
        """``(n, N + 1, D)`` seeded random trajectories, from the initial Gaussian or a full ``start`` state."""
    @property
    def report(self) -> Optional[Dict[str, Any]]:
        """How it was learned; ``None`` for a prior read from a file."""

class Reproduction:
    """A solved, certified and judged reproduction."""
    @property
    def times(self) -> np.ndarray: ...
    @property
    def names(self) -> List[str]: ...
    @property
    def states(self) -> np.ndarray:
        """``(N + 1, D)`` states (joint space for an arm)."""
    @property
    def positions(self) -> np.ndarray:
        """``(N + 1, d)``."""
    @property
    def velocities(self) -> np.ndarray:
        """``(N + 1, d)``."""
    @property
    def end_effector(self) -> Optional[np.ndarray]:
        """An arm's ``(N + 1, 6)`` end-effector states; ``None`` in task space."""
    @property
    def valid(self) -> bool: ...
    @property
    def converged(self) -> bool: ...
    @property
    def verdict(self) -> Dict[str, Any]: ...
    @property
    def certificate(self) -> Optional[Dict[str, Any]]: ...
    @property
    def report(self) -> Dict[str, Any]:
        """The report of ``clamp reproduce --report`` (``outputs`` null)."""
    @property
    def cost(self) -> float: ...
    def to_csv(self) -> str:
        """The trajectory CSV that ``clamp reproduce -o`` writes."""
    def save(self, path: PathLike) -> None:
        """Write the trajectory CSV."""

def learn(
    demos: Sequence[Demo],
    scene: SceneLike = None,
    learner: Optional[Plugin] = None,
    weight: Optional[Plugin] = None,
    align: Optional[str] = None,
    velocity: Optional[str] = None,
    steps: Optional[int] = None,
    band: Optional[int] = None,
    smooth_window: Optional[float] = None,
    duration: Union[str, float, None] = None,
    names: Optional[Sequence[str]] = None,
) -> Prior:
    """Learn a prior (``clamp learn``). Defaults: learner ``batch``; weight ``obstacle-hinge``
    with a scene, ``uniform`` without; align ``none``; velocity ``auto``; steps: the first
    demo's samples; duration ``mean``. ``names`` names the coordinates of array demos."""

def weights(
    demos: Sequence[Demo],
    scene: SceneLike,
    weight: Optional[Plugin] = None,
    body: Optional[Plugin] = None,
    radius: float = 0.0,
    names: Optional[Sequence[str]] = None,
) -> List[Dict[str, np.ndarray]]:
    """The importance weight of every sample (``clamp weights``): per demo ``{"t", "d", "w"}``
    (time, clearance in m, weight). Default weight ``obstacle-hinge``."""

def reproduce(
    prior: Union[Prior, PathLike],
    scene: SceneLike = None,
    start: Optional[ArrayLike] = None,
    goal: Optional[ArrayLike] = None,
    events: Union[Plugin, Sequence[Plugin], None] = None,
    solver: Plugin = "gauss-newton",
    robot: Optional[str] = None,
    body: Optional[Plugin] = None,
    radius: float = 0.0,
    start_q: Optional[ArrayLike] = None,
    goal_q: Optional[ArrayLike] = None,
    base: Optional[str] = None,
    tip: Optional[str] = None,
    qc: Optional[float] = None,
    initial: Optional[str] = None,
    velocity_limits: bool = True,
    velocity_scale: float = 1.0,
    collision: bool = True,
    verdict: Union[str, Dict[str, float], None] = None,
    refine_passes: int = 3,
    coarse: str = "auto",
) -> Reproduction:
    """Reproduce a skill (``clamp reproduce``): the MAP trajectory of ``prior`` in ``scene``
    from ``start`` to ``goal`` under ``events``, certified and judged. ``robot`` (``"jaco2"``
    or a URDF path) reproduces with the whole arm (``start``/``goal`` its end effector's,
    or ``start_q``/``goal_q`` joint angles); a scene with obstacles gets the
    ``collision-hinge`` event unless an event keeps the body clear or ``collision=False``."""

def fk(
    joints: ArrayLike,
    robot: str = "jaco2",
    base: Optional[str] = None,
    tip: Optional[str] = None,
    times: Optional[ArrayLike] = None,
    velocities: Optional[ArrayLike] = None,
    frames: str = "tip",
) -> Union[np.ndarray, Tuple[np.ndarray, np.ndarray]]:
    """Forward kinematics (``clamp fk``): ``(T, n)`` joint angles (or one ``(n,)``) to
    ``(T, 3)`` end-effector positions; ``(positions, velocities)`` with ``velocities``."""

def ik(
    positions: ArrayLike,
    robot: str = "jaco2",
    base: Optional[str] = None,
    tip: Optional[str] = None,
    times: Optional[ArrayLike] = None,
    velocities: Optional[ArrayLike] = None,
    initial: Optional[ArrayLike] = None,
) -> Union[np.ndarray, Tuple[np.ndarray, np.ndarray]]:
    """Inverse kinematics (``clamp ik``): ``(T, 3)`` end-effector positions (T >= 4) to
    ``(T, n)`` joint angles, continuous along the path."""

def plugins() -> List[Dict[str, Any]]:
    """Every registered plugin (``clamp plugins --json``)."""

def run(experiment: Optional[PathLike] = None, out: Optional[PathLike] = None) -> Dict[str, Any]:
    """Run an experiment (``clamp run``), write its outputs to ``out`` (default
    ``runs/<name>``) and return its ``metrics.json``."""

class Learner:
    """An incremental learner; its state is the file ``clamp learn --state`` and
    ``clamp update`` read and write."""
    def __init__(
        self,
        learner: Optional[Plugin] = None,
        weight: Optional[Plugin] = None,
        align: Optional[str] = None,
        velocity: Optional[str] = None,
        steps: Optional[int] = None,
        band: Optional[int] = None,
        smooth_window: Optional[float] = None,
        duration: Union[str, float, None] = None,
    ) -> None:
        """Default learner ``incremental``, weight ``obstacle-hinge`` (``uniform`` in a room
        without obstacles weighs every state 1)."""
    def update(self, demos: Sequence[Demo], scene: SceneLike = None, names: Optional[Sequence[str]] = None) -> None:
        """Assimilate demonstrations recorded in ``scene``; the first call's first demo sets the grid."""
    @property
    def count(self) -> int: ...
    @property
    def prior(self) -> Prior:
        """The prior of every demonstration assimilated so far."""
    def state_json(self) -> str:
        """The state file's text."""
    def save_state(self, path: PathLike) -> None:
        """Write the state file."""
    @staticmethod
    def load_state(path: PathLike) -> "Learner":
        """Resume a state file (``save_state``, ``clamp learn --state``, ``clamp update``)."""
