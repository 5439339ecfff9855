from typing import Any, List, Optional, Sequence, Tuple

class SceneError(ValueError):
    key: str
    value: Any
    rule: str
    def __init__(self, message: str, key: str = "", value: Any = None, rule: str = "") -> None: ...

class SolveError(RuntimeError):
    stop: Optional[str]
    residual: Optional[float]
    history: List[Tuple[float, float, float, float]]
    load_path: List[float]
    def __init__(
        self,
        message: str,
        stop: Optional[str] = None,
        residual: Optional[float] = None,
        history: Sequence[Tuple[float, float, float, float]] = (),
        load_path: Sequence[float] = (),
    ) -> None: ...
