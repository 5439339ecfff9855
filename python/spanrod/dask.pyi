from typing import Any, Mapping, Sequence, Union

import pandas as pd

from . import Scene

def run_cases(
    client: Any,
    scene: Scene,
    cases: Union[pd.DataFrame, Sequence[Mapping[str, float]]],
    chunk: int = ...,
) -> pd.DataFrame: ...
