"""The package's exceptions: what the library refuses and how a solve fails."""

from __future__ import annotations

from typing import Any, List, Optional, Sequence, Tuple

__all__ = ["SceneError", "SolveError"]


class SceneError(ValueError):
    """A scene (or a value set in one, or a case table) that breaks a rule.

    ``str(e)`` is the message ``spanrod`` prints: the dotted key, then what
    is wrong and the rule it breaks.

    Attributes:
        key: the dotted key path of the offending entry (``"ends.pl.x.force"``),
            ``""`` for the scene as a whole.
        value: the value given at ``key`` (a number, string, list or dict as
            read), or ``None`` when the key names no entry.
        rule: what is wrong and the rule it breaks (the message without the key).
    """

    def __init__(self, message: str, key: str = "", value: Any = None, rule: str = ""):
        super().__init__(message)
        self.key = key
        self.value = value
        self.rule = rule or message

    def __reduce__(self):
        return (type(self), (str(self), self.key, self.value, self.rule))


class SolveError(RuntimeError):
    """A solve that failed: Newton did not converge, a singular Jacobian, a
    free rigid motion, ... A failed solve never returns a shape.

    ``str(e)`` is the message ``spanrod solve`` prints.

    Attributes:
        stop: why the solver stopped (``"max_iterations"``, ``"singular"``,
            ``"line_search"``, ``"non_finite"``, ``"turned_back"``,
            ``"step_limit"``, or ``"converged"`` when the converged point was
            refused, e.g. out of global equilibrium); ``None`` without a record.
        residual: the final scaled residual (dimensionless).
        history: the residual history, one ``(lambda, residual, step, damping)``
            per Newton iteration over all load steps (``lambda`` the load
            fraction, ``residual`` and ``step`` scaled infinity norms,
            ``damping`` the line-search factor).
        load_path: the converged load fractions, in order.
    """

    def __init__(
        self,
        message: str,
        stop: Optional[str] = None,
        residual: Optional[float] = None,
        history: Sequence[Tuple[float, float, float, float]] = (),
        load_path: Sequence[float] = (),
    ):
        super().__init__(message)
        self.stop = stop
        self.residual = residual
        self.history: List[Tuple[float, float, float, float]] = [tuple(h) for h in history]
        self.load_path: List[float] = list(load_path)

    def __reduce__(self):
        return (
            type(self),
            (str(self), self.stop, self.residual, self.history, self.load_path),
        )
