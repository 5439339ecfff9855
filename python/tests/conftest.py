"""Shared fixtures: the repository's examples and the `spanrod` command the
package is checked against (SPANROD_BIN, by default target/release/spanrod,
which `cargo test --workspace --release` builds)."""

import os
import pathlib
import subprocess

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]
EXAMPLES = sorted((ROOT / "examples").glob("*.toml"))


def cli_path() -> pathlib.Path:
    return pathlib.Path(os.environ.get("SPANROD_BIN", ROOT / "target" / "release" / "spanrod"))


@pytest.fixture(scope="session")
def cli():
    path = cli_path()
    if not path.is_file():
        pytest.fail(f"the spanrod command is not built at {path} (cargo build --release, or set SPANROD_BIN)")

    def run(*args, check=True):
        out = subprocess.run([str(path), *map(str, args)], capture_output=True, text=True)
        if check and out.returncode != 0:
            raise AssertionError(f"spanrod {' '.join(map(str, args))}: {out.stderr}")
        return out

    return run
