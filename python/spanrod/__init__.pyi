# Type stubs of the package spanrod (the documentation is in __init__.py).
import os
from typing import Any, Dict, List, Mapping, Optional, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt
import pandas as pd

from ._errors import SceneError as SceneError
from ._errors import SolveError as SolveError

CHAIN: int
NODE_FIELDS: Tuple[str, ...]

_Array = npt.NDArray[np.float64]

class Scene:
    @classmethod
    def from_toml(cls, source: Union[str, os.PathLike[str]]) -> Scene: ...
    @classmethod
    def from_dict(cls, d: Mapping[str, Any]) -> Scene: ...
    def with_values(self, values: Mapping[str, float]) -> Scene: ...
    def to_dict(self) -> Dict[str, Any]: ...
    def to_toml(self) -> str: ...
    def numbers(self) -> List[str]: ...
    def output_names(self) -> List[str]: ...

class Solution:
    s: _Array
    r: _Array
    q: _Array
    force: _Array
    moment: _Array
    force_body: _Array
    moment_body: _Array
    curvature: _Array
    effective_tension: Optional[_Array]
    true_tension: Optional[_Array]
    mises: Optional[_Array]
    mises_triaxial: Optional[_Array]
    converged: bool
    iterations: int
    residual: float
    tolerance: float
    seconds: float
    load_steps: int
    warnings: List[str]
    critical_points: List[Dict[str, Any]]
    branch_switches: List[Dict[str, Any]]
    seabed: Optional[Dict[str, Any]]
    contact_force: Optional[_Array]
    contact_force_per_length: Optional[_Array]
    friction_force: Optional[_Array]
    friction_force_per_length: Optional[_Array]
    lateral_friction_force: Optional[_Array]
    lateral_friction_force_per_length: Optional[_Array]
    stability: str
    unstable_directions: Optional[int]
    stability_reason: Optional[str]
    unconfirmed_crossings: int
    crossings_relaxed: bool
    load_path_scheme: str
    correction_iterations: Optional[int]
    elimination_threads: Optional[int]
    reactions: Dict[str, Dict[str, _Array]]
    @property
    def stiffness(self) -> Dict[str, Any]: ...
    @property
    def nodes(self) -> int: ...
    def to_dict(self) -> Dict[str, Any]: ...

def solve(scene: Scene, *, threads: int = 1) -> Solution: ...
def buckle(
    scene: Scene,
    up_to: float,
    *,
    modes: int = 1,
    method: str = "nonlinear",
    reference_multiplier: float = 0.0,
) -> Dict[str, Any]: ...
def modes(
    scene: Scene,
    count: int = 6,
    *,
    mass_per_length: Optional[float] = None,
    added_mass_per_length: Optional[float] = None,
    rotary_per_length: Optional[Sequence[float]] = None,
) -> Dict[str, Any]: ...
def sweep(
    scene: Scene,
    cases: Union[pd.DataFrame, Sequence[Mapping[str, float]]],
    *,
    chain: int = ...,
    threads: Optional[int] = None,
) -> pd.DataFrame: ...
