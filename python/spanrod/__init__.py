"""spanrod: the 3D large-deformation static equilibrium of single-span elastic
rods (Kirchhoff rods restrained only at their two ends, under end loads and
distributed loads), from Python.

Units are SI everywhere: m, N, N m, rad, Pa, s.

    >>> import spanrod
    >>> scene = spanrod.Scene.from_toml("examples/cantilever.toml")
    >>> sol = spanrod.solve(scene)
    >>> sol.r.shape                      # (nodes, 3), m
    (41, 3)
    >>> table = spanrod.sweep(scene, [{"ends.pl.z.force": -1.0}, {"ends.pl.z.force": -2.0}])

A scene is read from TOML (``docs/scene.md`` lists every key) or from a dict
of the same tables; ``scene.with_values({...})`` sets numbers by the dotted
keys ``spanrod sweep`` takes. ``solve`` returns a :class:`Solution` whose
arrays are the nodes of ``spanrod solve --json``, bit for bit. ``sweep``
solves a case table in warm-started chains, as ``spanrod sweep --cases``
does; :mod:`spanrod.dask` spreads one over a ``dask.distributed`` cluster.
Every solve runs with the GIL released; scenes, solutions and errors pickle.
Bad input raises :class:`SceneError`, a failed solve :class:`SolveError`.
"""

from __future__ import annotations

import json
import os
from typing import Any, Dict, Iterable, List, Mapping, Optional, Sequence, Union

import numpy as np

from . import _spanrod
from ._errors import SceneError, SolveError

__all__ = [
    "CHAIN",
    "NODE_FIELDS",
    "Scene",
    "SceneError",
    "Solution",
    "SolveError",
    "buckle",
    "modes",
    "solve",
    "sweep",
]

#: The default length (cases) of a case table's warm-start chains, as
#: ``spanrod sweep --cases`` has it.
CHAIN: int = _spanrod.CHAIN

#: The per-node arrays of a :class:`Solution`, in the order of the JSON nodes.
NODE_FIELDS = (
    "s",
    "r",
    "q",
    "force",
    "moment",
    "force_body",
    "moment_body",
    "curvature",
    "effective_tension",
    "true_tension",
    "mises",
    "mises_triaxial",
    "contact_force",
    "contact_force_per_length",
    "friction_force",
    "friction_force_per_length",
    "lateral_friction_force",
    "lateral_friction_force_per_length",
)


def _plain(obj: Any) -> Any:
    """numpy scalars and arrays in a scene dict as plain Python values."""
    if isinstance(obj, np.generic):
        return obj.item()
    if isinstance(obj, np.ndarray):
        return obj.tolist()
    raise TypeError(f"{type(obj).__name__} is not a scene value (numbers, strings, lists, tables)")


def _scene_from_json(text: str) -> "Scene":
    return Scene(_spanrod.scene_from_json(text))


class Scene:
    """A checked scene: a rod, its two ends and the effects acting on it.

    Build one with :meth:`from_toml` or :meth:`from_dict`; it is immutable
    (:meth:`with_values` returns a new one) and pickles.
    """

    __slots__ = ("_inner",)

    def __init__(self, inner: Any):
        if not isinstance(inner, _spanrod._Scene):
            raise TypeError("use Scene.from_toml(text_or_path) or Scene.from_dict(d)")
        self._inner = inner

    @classmethod
    def from_toml(cls, source: Union[str, "os.PathLike[str]"]) -> "Scene":
        """Reads a scene from TOML: a path (a ``pathlib.Path``, or a string
        of one line without ``=``: no TOML scene is that short) or the TOML
        text itself.

        Raises :class:`SceneError` naming the key, the value and the rule (a
        syntax error names the line and column); ``OSError`` when a file
        cannot be read (``FileNotFoundError`` for a path that names none).
        """
        if isinstance(source, os.PathLike) or (
            isinstance(source, str) and "\n" not in source and "=" not in source
        ):
            with open(source, encoding="utf-8") as f:
                text = f.read()
        elif isinstance(source, str):
            text = source
        else:
            raise TypeError("from_toml takes TOML text or a path")
        return cls(_spanrod.scene_from_toml(text))

    @classmethod
    def from_dict(cls, d: Mapping[str, Any]) -> "Scene":
        """Reads a scene from a dict of the TOML file's tables
        (``{"rod": {"length": 10.0, "elements": 40}, ...}``); integers stay
        integers, so ``rod.elements`` must be an ``int``.

        Raises :class:`SceneError` as :meth:`from_toml` does.
        """
        if not isinstance(d, Mapping):
            raise TypeError("from_dict takes a dict of the scene's tables")
        try:
            text = json.dumps(d, default=_plain, allow_nan=False)
        except ValueError as e:
            raise SceneError(f"not a scene table: {e}", "", None, f"not a scene table: {e}") from None
        return cls(_spanrod.scene_from_json(text))

    def with_values(self, values: Mapping[str, float]) -> "Scene":
        """A new scene: this one with each dotted key set to its number
        (``{"ends.p0.position.0": 3.0, "effects.1.direction": 30.0}``), the
        keys ``spanrod sweep --vary`` and ``--set`` take, then checked.

        Raises :class:`SceneError` naming the key, the value and the rule.
        """
        items = []
        for k, v in dict(values).items():
            try:
                items.append((str(k), float(v)))
            except (TypeError, ValueError):
                raise SceneError(f"{k}: {v!r} is not a number", str(k), v, f"{v!r} is not a number") from None
        return Scene(self._inner.with_values(items))

    def to_dict(self) -> Dict[str, Any]:
        """The scene's tables as a dict (what :meth:`from_dict` reads)."""
        return json.loads(self._inner.to_json())

    def to_toml(self) -> str:
        """The scene as TOML text (what :meth:`from_toml` reads)."""
        return self._inner.to_toml()

    def numbers(self) -> List[str]:
        """The dotted key of every number in the scene: what
        :meth:`with_values` and a case table can set."""
        return self._inner.numbers()

    def output_names(self) -> List[str]:
        """The output columns :func:`sweep` gives for this scene (units in
        ``docs/scene.md``, "Sweeps")."""
        return self._inner.output_names()

    def __reduce__(self):
        return (_scene_from_json, (self._inner.to_json(),))

    def __repr__(self) -> str:
        rod = self.to_dict().get("rod", {})
        return f"<spanrod.Scene rod={rod!r}>"


class Solution:
    """One converged solve: the per-node arrays of the JSON nodes, the solve
    report and the support reactions. A failed solve raises
    :class:`SolveError` instead: a Solution is always converged.

    Node arrays (numpy ``float64``; ``nodes`` rows, from P0; both nodes of a
    joint listed), in inertial axes unless named ``_body``:
        ``s`` (m, shape (nodes,)), ``r`` (m, (nodes, 3)), ``q`` (unit
        quaternion, scalar first, body to inertial, (nodes, 4)), ``force``
        (N), ``moment`` (N m), ``force_body``, ``moment_body``, ``curvature``
        (1/m, body axes), and for pipes ``effective_tension``,
        ``true_tension`` (N), ``mises`` (Pa) and, where pressures are known,
        ``mises_triaxial`` (Pa); ``None`` where the scene has none.

    Report: ``converged``, ``iterations`` (Newton iterations, all load
    steps), ``residual`` (final scaled residual), ``tolerance``, ``seconds``
    (wall time of the solve itself), ``load_steps``,
    ``iterations_all_starts`` and ``load_steps_all_starts`` (the work of every
    start tried), ``starts`` (each start tried: ``start``, ``converged``,
    ``error``, ``iterations``, ``load_steps``, ``reached``), ``warnings`` (one
    sentence each: an unstable answer, a path that stepped across critical
    points), ``critical_points``, ``branch_switches`` (the bifurcated
    branches the load path switched onto: ``critical_lambda``,
    ``to_lambda``, ``kind``, ``change``), ``stability`` (``"stable"``,
    ``"unstable"`` or ``"undetermined"``), ``unstable_directions`` (an int,
    or ``None`` when undetermined), ``stability_reason``,
    ``unconfirmed_crossings``,
    ``crossings_relaxed``, ``load_path_scheme``, ``correction_iterations``,
    ``elimination_threads``; ``reactions``: ``{"p0": {"force", "moment"},
    "pl": {...}}``, the loads the supports apply (N, N m); ``stiffness``: the
    stiffness of the equilibrium at its ends, the JSON's ``stiffness`` value
    (``matrix``, ``pl``, ``tangent``, ``components``, ``units``, ...;
    ``docs/solver.md``), computed the first time it is read (with the GIL
    released; about one Newton iteration's work, not part of the call's
    time); ``seabed``: the JSON's ``seabed`` value (laid
    length, touchdown, total contact force), ``None`` without a seabed, when
    the node arrays ``contact_force`` (N) and ``contact_force_per_length``
    (N/m) are ``None`` too; with friction ``friction_force`` (N) and
    ``friction_force_per_length`` (N/m, along the rod, positive toward
    increasing s), and with a seabed slip across the rod
    ``lateral_friction_force`` (N) and ``lateral_friction_force_per_length``
    (N/m, positive toward the rod's left), each ``None`` where the JSON's
    nodes have no such key.
    """

    def __init__(self, fields: Dict[str, Any]):
        fields = dict(fields)
        if "stiffness" in fields:
            fields["_stiffness"] = fields.pop("stiffness")
        self.__dict__.update(fields)

    @classmethod
    def _from_native(cls, d: Dict[str, Any]) -> "Solution":
        # `_native` holds the solve itself until the stiffness is read.
        fields: Dict[str, Any] = {name: None for name in NODE_FIELDS}
        fields["_native"] = d.pop("native")
        for name, (raw, width) in d.pop("columns").items():
            a = np.frombuffer(raw, dtype="<f8").astype(np.float64)
            fields[name] = a if width == 1 else a.reshape(-1, width)
        (f0, m0), (fl, ml) = d.pop("reactions")
        fields["reactions"] = {
            "p0": {"force": np.array(f0), "moment": np.array(m0)},
            "pl": {"force": np.array(fl), "moment": np.array(ml)},
        }
        fields.update(d)
        return cls(fields)

    @property
    def stiffness(self) -> Dict[str, Any]:
        """The stiffness of the equilibrium at its ends, the JSON's
        ``stiffness`` value; computed the first time it is read."""
        try:
            return self.__dict__["_stiffness"]
        except KeyError:
            k = self.__dict__["_native"].stiffness()
            self.__dict__["_stiffness"] = k
            # Nothing else needs the solve: let it go.
            self.__dict__.pop("_native", None)
            return k

    def __getstate__(self) -> Dict[str, Any]:
        # The solve itself does not pickle: the stiffness goes in its place.
        self.stiffness
        return {k: v for k, v in self.__dict__.items() if k != "_native"}

    def __setstate__(self, state: Dict[str, Any]) -> None:
        self.__dict__.update(state)

    @property
    def nodes(self) -> int:
        """The number of nodes."""
        return len(self.s)

    def to_dict(self) -> Dict[str, Any]:
        """The solve as the JSON document ``spanrod solve --json`` writes
        (same keys, plain Python values), with ``warnings`` beside them."""
        nodes = []
        for i in range(self.nodes):
            node: Dict[str, Any] = {}
            for name in NODE_FIELDS:
                a = getattr(self, name)
                if a is None:
                    continue
                v = a[i]
                if name == "mises_triaxial" and np.isnan(v):
                    continue
                node[name] = v.tolist() if a.ndim == 2 else float(v)
            nodes.append(node)
        return {
            "units": "SI: m, N, N m, rad, Pa, s",
            "converged": self.converged,
            "iterations": self.iterations,
            "residual": self.residual,
            "tolerance": self.tolerance,
            "seconds": self.seconds,
            "load_steps": self.load_steps,
            "iterations_all_starts": self.iterations_all_starts,
            "load_steps_all_starts": self.load_steps_all_starts,
            "starts": [dict(a) for a in self.starts],
            "critical_points": [dict(c) for c in self.critical_points],
            "branch_switches": [dict(b) for b in self.branch_switches],
            "stability": self.stability,
            "unstable_directions": self.unstable_directions,
            "stability_reason": self.stability_reason,
            "unconfirmed_crossings": self.unconfirmed_crossings,
            "crossings_relaxed": self.crossings_relaxed,
            "load_path_scheme": self.load_path_scheme,
            "correction_iterations": self.correction_iterations,
            "elimination_threads": self.elimination_threads,
            "reactions": {
                end: {k: v.tolist() for k, v in loads.items()} for end, loads in self.reactions.items()
            },
            "stiffness": self.stiffness,
            "nodes": nodes,
            "warnings": list(self.warnings),
            **({} if self.seabed is None else {"seabed": self.seabed}),
        }

    def __repr__(self) -> str:
        return (
            f"<spanrod.Solution {self.nodes} nodes, {self.iterations} iterations, "
            f"residual {self.residual:.3e}, {self.seconds:.4f} s>"
        )


def _inner(scene: Any) -> Any:
    if not isinstance(scene, Scene):
        raise TypeError(f"expected a spanrod.Scene, got {type(scene).__name__}")
    return scene._inner


def solve(scene: Scene, *, threads: int = 1) -> Solution:
    """Solves ``scene`` from its type's starting strategy along the load path,
    with the scene's ``[solver]`` settings: what ``spanrod solve`` runs.

    The GIL is released while the solve runs, so threads solving other
    scenes run at once.

    Args:
        scene: a :class:`Scene`.
        threads: 1 or 2; with 2, meshes of at least 256 elements are
            eliminated from both ends at once (``spanrod solve --threads``).

    Returns:
        a :class:`Solution` (arrays bit for bit those of ``spanrod solve --json``).

    Raises:
        SolveError: the solve failed (with the solver's residual history).
        SceneError: the scene's model was refused.
        ValueError: ``threads`` out of range.
    """
    return Solution._from_native(_spanrod.solve(_inner(scene), int(threads)))


def buckle(
    scene: Scene,
    up_to: float,
    *,
    modes: int = 1,
    method: str = "nonlinear",
    reference_multiplier: float = 0.0,
) -> Dict[str, Any]:
    """The critical multipliers of ``scene``'s loads up to ``up_to``: what
    ``spanrod buckle SCENE --up-to UP_TO --modes MODES --method METHOD
    --reference-multiplier M0 --json FILE`` writes, as a dict
    (``critical_loads``, ascending, each with ``multiplier``, ``kind``,
    ``bracket``, ``located``, ``located_on`` and ``mode``; with ``method``
    ``"linear"`` or ``"both"`` also ``linearised``; ``docs/solver.md``,
    "Critical loads").

    The GIL is released while it runs.

    Args:
        scene: a :class:`Scene` whose loads are conservative.
        up_to: the largest multiplier searched (finite, positive).
        modes: how many of the lowest located critical loads carry their
            mode (the linearised method computes this many loads; at least 1).
        method: ``"nonlinear"`` (exact, on the load path), ``"linear"``
            (the linearised eigenproblem about a reference state) or
            ``"both"``.
        reference_multiplier: the linearised method's reference state, as a
            multiplier of the loads (at least 0, below ``up_to``).

    Raises:
        SceneError: the scene's loads are not conservative, or a value is
            out of range (named in the message).
        SolveError: the load path or the reference state's solve failed.
        ValueError: ``method`` or ``modes`` out of range.
    """
    text = _spanrod.buckle(
        _inner(scene), float(up_to), int(modes), str(method), float(reference_multiplier)
    )
    return json.loads(text)


def modes(
    scene: Scene,
    count: int = 6,
    *,
    mass_per_length: Optional[float] = None,
    added_mass_per_length: Optional[float] = None,
    rotary_per_length: Optional[Sequence[float]] = None,
) -> Dict[str, Any]:
    """The ``count`` lowest natural frequencies and mode shapes of small
    vibrations about ``scene``'s static equilibrium: what ``spanrod modes
    SCENE --count COUNT --json FILE`` writes, as a dict (``modes``,
    ascending, each with ``frequency`` in Hz and ``nodes``, each node's
    ``s``, ``displacement`` and ``rotation`` scaled to a largest
    displacement of 1; ``stability`` of the equilibrium; ``skipped``,
    ``iterations``, ``settled``; ``inertia`` per element with its sources;
    ``docs/solver.md``, "Natural frequencies").

    The inertia per length is the scene's where it says it (a pipe section,
    its contents, a ``hydro`` effect's added mass, ``docs/scene.md``,
    "Inertia"); each value given here replaces the scene's along the whole
    rod, as the command-line options do. The GIL is released while it runs.

    Args:
        scene: a :class:`Scene` (midpoint scheme).
        count: how many of the lowest modes (at least 1).
        mass_per_length: mass per length of the rod and its contents (kg/m).
        added_mass_per_length: added mass of the water per length, normal to
            the tangent (kg/m).
        rotary_per_length: rotary inertia per length about d1, d2, d3 (kg m),
            three values.

    Raises:
        SceneError: no mass for an element (a section given by its
            stiffnesses), an inertia or ``count`` out of range, or a scheme
            without a mass matrix (named in the message).
        SolveError: the static solve failed, or the subspace iteration did
            not settle (the frequencies are not returned).
        ValueError: ``rotary_per_length`` not three values.
    """
    text = _spanrod.modes(
        _inner(scene),
        int(count),
        None if mass_per_length is None else float(mass_per_length),
        None if added_mass_per_length is None else float(added_mass_per_length),
        None if rotary_per_length is None else [float(v) for v in rotary_per_length],
    )
    return json.loads(text)


def _case_rows(cases: Any) -> "tuple[List[str], List[List[float]], Any]":
    """The keys, the rows and the index of a case table (a pandas DataFrame
    or a list of dicts with the same keys)."""
    if hasattr(cases, "columns") and hasattr(cases, "to_numpy"):
        keys = [str(c) for c in cases.columns]
        rows = []
        for i, row in enumerate(cases.itertuples(index=False, name=None)):
            rows.append([_number(keys[k], v, i) for k, v in enumerate(row)])
        return keys, rows, cases.index
    cases = list(cases)
    if not cases:
        raise SceneError("no cases: the table is empty", "", None, "no cases: the table is empty")
    keys = [str(k) for k in cases[0]]
    rows = []
    for i, case in enumerate(cases):
        if not isinstance(case, Mapping):
            raise TypeError(f"case {i + 1}: expected a dict of key: value, got {type(case).__name__}")
        if sorted(map(str, case)) != sorted(keys):
            rule = f"the keys {sorted(map(str, case))} differ from the first case's {sorted(keys)}"
            raise SceneError(f"case {i + 1}: {rule}", "", None, rule)
        by_key = {str(k): v for k, v in case.items()}
        rows.append([_number(k, by_key[k], i) for k in keys])
    return keys, rows, None


def _number(key: str, v: Any, i: int) -> float:
    try:
        return float(v)
    except (TypeError, ValueError):
        rule = f"{v!r} is not a number"
        raise SceneError(f"case {i + 1}, {key}: {rule}", key, v, rule) from None


def sweep(
    scene: Scene,
    cases: Any,
    *,
    chain: int = CHAIN,
    threads: Optional[int] = None,
):
    """Solves a case table: each case is ``scene`` with the case's keys set
    (the dotted keys of ``spanrod sweep``), in chains of ``chain``
    consecutive cases, each case warm-started from the one before it in its
    chain: the code ``spanrod sweep --cases`` runs, so the numbers are the
    CLI's for the same ``chain``. They depend on ``chain``, never on
    ``threads``.

    Args:
        scene: the base :class:`Scene`.
        cases: a pandas DataFrame (one column per key) or a list of dicts
            with the same keys, values in the keys' SI units.
        chain: cases per warm-start chain (``spanrod sweep --chain``).
        threads: chains solved at once (default: the available cores). The
            GIL is released meanwhile.

    Returns:
        a pandas DataFrame, one row per case: the keys, ``converged``, the
        outputs (:meth:`Scene.output_names`; NaN where a case failed),
        ``iterations``, ``warm``, ``stability``, ``unstable_directions`` (as
        the CSV's, ``None`` where empty) and ``error`` (why a case failed, else
        ``None``); the DataFrame's index when ``cases`` is one.

    Raises:
        SceneError: a bad key or value, naming the case.
        ImportError: pandas is not installed (``pip install spanrod[pandas]``).
    """
    try:
        import pandas as pd
    except ImportError as e:  # pragma: no cover - pandas is in the test extras
        raise ImportError("spanrod.sweep returns a pandas.DataFrame: pip install spanrod[pandas]") from e
    keys, rows, index = _case_rows(cases)
    if threads is None:
        threads = os.cpu_count() or 1
    return pd.DataFrame(_sweep_columns(scene, keys, rows, chain, threads), index=index)


def _sweep_columns(scene: Scene, keys: List[str], rows: List[List[float]], chain: int, threads: int) -> Dict[str, list]:
    """The columns of :func:`sweep`'s table as lists (what a Dask task
    returns: plain lists pickle cheaply)."""
    return _spanrod.sweep_cases(_inner(scene), keys, rows, int(chain), int(threads))
