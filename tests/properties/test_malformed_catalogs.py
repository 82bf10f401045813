"""Malformed catalogs never let a traceback escape ``modelassess validate``.

Hypothesis mutates one small valid catalog — deletes keys, renames them
(misspellings), replaces values by random strings, numbers, negative and
non-finite values, nests them in lists and tables, adds keys — and may then
damage the TOML text itself.  Whatever comes out, ``validate`` either accepts
it (exit code 0) or prints one message starting with ``error:`` (exit code 2).
"""

from __future__ import annotations

import contextlib
import copy
import io
import tempfile
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pytest
import tomli_w
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from modelassess.cli import main

VALID: dict[str, Any] = {
    "title": "fuzzed",
    "seed": 5,
    "responses": ["DIF_u", "acc_norm"],
    "sweep": {"loading.speed": [20.0, 25.0]},
    "sampling": {"samples": 1, "subsamples": 2, "block_size": 64},
    "parameters": {
        "bridge": {"euler_bernoulli_beam": {"preset": "pirton_lane", "n_modes": 2, "elements_per_span": 8,
                                            "spans": [40.0], "damping_ratio": 0.02, "damping_model": "modal"}},
        "vehicle": {"quarter_truck_2dof": {"sprung_mass": 36000.0}},
        "road": {"iso8608": {"road_class": "A"}},
    },
    "models": [
        {"name": "smooth", "loading": "bvi_smooth", "vehicle": "quarter_truck_2dof",
         "bridge": "euler_bernoulli_beam", "bearing": "pinned"},
        {"name": "rough", "loading": "bvi_rough", "vehicle": "quarter_truck_2dof",
         "bridge": "euler_bernoulli_beam", "bearing": "elastomeric", "road": "iso8608",
         "parameters": {"bearing": {"elastomeric": {"vertical_stiffness": 2e9}}}},
    ],
}

# Real names and near misses, so that mutations reach the deeper checks.  Not 'plugins': a
# random module name that happens to exist would be imported; not 'max_time_step' with a
# huge mesh: that would compute modes of a huge model.  Both are covered by unit tests.
NAMES = ["title", "seed", "output", "responses", "sweep", "sampling", "samples", "subsamples", "block_size",
         "parameters", "models", "name", "preset", "loading", "loadng", "vehicle", "bridge", "bearing", "road",
         "bvi_smooth", "bvi_smoth", "bvi_rough", "moving_weight", "euler_bernoulli_beam", "quarter_truck_2dof",
         "tractor_semitrailer_8dof", "pinned", "elastomeric", "iso8608", "n_modes", "spans", "damping_ratio",
         "dampin_ratio", "mass_per_length", "speed", "loading.speed", "bridge.n_modes", "bridge.damping_model",
         "DIF_u", "DIF_eps", "acc_norm", "pirton_lane", "deibuel", "A", "Z", "modal", "rayleigh"]

TEXT = st.text(st.characters(blacklist_categories=("Cs",)), max_size=8)
KEYS = st.one_of(st.sampled_from(NAMES), TEXT)
SCALARS = st.one_of(
    st.sampled_from([0, -1, 1, 2, 0.0, -0.5, 0.5, 1.0, 1e308, -1e308, 2**63, -(2**70), "", *NAMES]),
    st.integers(-(10**6), 10**6),
    st.integers(),
    st.floats(allow_nan=True, allow_infinity=True),
    st.booleans(),
    TEXT,
    st.dates(),
)
VALUES = st.recursive(SCALARS, lambda inner: st.lists(inner, max_size=3) | st.dictionaries(KEYS, inner, max_size=3),
                      max_leaves=6)

INVALID_TOML = ["= =", "[", "[[", "]", '"', "'''", "{", "a = [1,", "\n[sampling]\n", "\n[[models]]\n", "\x00",
                "\nseed = 1\n", "key", " = 3", "\\u12", "#", "\n[parameters]\nbridge = 1\n", "1979-05-27T07:32",
                "inf", "nan", "0x", "\t", "\r"]


def paths(node: Any, prefix: tuple[Any, ...] = ()) -> Iterator[tuple[Any, ...]]:
    """Every key path below ``node`` (tables and list items)."""
    items = node.items() if isinstance(node, dict) else enumerate(node) if isinstance(node, list) else ()
    for key, child in items:
        yield (*prefix, key)
        yield from paths(child, (*prefix, key))


def parent_of(root: dict[str, Any], path: tuple[Any, ...]) -> Any:
    node: Any = root
    for key in path[:-1]:
        node = node[key]
    return node


def misspell(key: str, data: st.DataObject) -> str:
    if len(key) > 1 and data.draw(st.booleans()):
        i = data.draw(st.integers(0, len(key) - 1))
        return key[:i] + key[i + 1:]
    return data.draw(KEYS)


def mutate(catalog: dict[str, Any], data: st.DataObject) -> None:
    """Apply one random structural mutation in place."""
    everything = list(paths(catalog))
    op = data.draw(st.sampled_from(["delete", "replace", "replace", "add", "rename", "nest"]))
    if op == "add" or not everything:
        tables = [()] + [p for p in everything if isinstance(parent_of(catalog, (*p, None)), dict)]
        table = parent_of(catalog, (*data.draw(st.sampled_from(tables)), None))
        table[data.draw(KEYS)] = data.draw(VALUES)
        return
    path = data.draw(st.sampled_from(everything))
    parent, key = parent_of(catalog, path), path[-1]
    if op == "delete":
        del parent[key]
    elif op == "replace":
        parent[key] = data.draw(VALUES)
    elif op == "nest":
        parent[key] = data.draw(st.sampled_from([[parent[key]], {data.draw(KEYS): parent[key]}]))
    elif isinstance(parent, dict):  # rename
        parent[misspell(str(key), data)] = parent.pop(key)


def damage(text: str, data: st.DataObject) -> str:
    """Insert an invalid fragment, cut the text short, or duplicate a line."""
    op = data.draw(st.sampled_from(["insert", "truncate", "duplicate"]))
    at = data.draw(st.integers(0, len(text)))
    if op == "insert":
        return text[:at] + data.draw(st.sampled_from(INVALID_TOML) | TEXT) + text[at:]
    if op == "truncate":
        return text[:at]
    lines = text.splitlines(keepends=True)
    i = data.draw(st.integers(0, len(lines) - 1))
    return "".join([*lines[: i + 1], lines[i], *lines[i + 1:]])


@pytest.fixture(scope="module")
def workdir() -> Iterator[Path]:
    with tempfile.TemporaryDirectory(prefix="malformed-") as name:
        yield Path(name)


def validate(path: Path) -> tuple[int, str]:
    err, out = io.StringIO(), io.StringIO()
    with contextlib.redirect_stderr(err), contextlib.redirect_stdout(out):
        code = main(["validate", str(path)])
    return code, err.getvalue() + out.getvalue()


def test_the_unmutated_catalog_is_valid(workdir: Path) -> None:
    path = workdir / "valid.toml"
    path.write_text(tomli_w.dumps(VALID), encoding="utf-8")
    code, output = validate(path)
    assert code == 0, output


@settings(max_examples=100, deadline=None, derandomize=True, database=None,
          suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large])
@given(data=st.data())
def test_validate_never_lets_a_traceback_escape(workdir: Path, data: st.DataObject) -> None:
    catalog = copy.deepcopy(VALID)
    for _ in range(data.draw(st.integers(1, 3), label="mutations")):
        mutate(catalog, data)
    text = tomli_w.dumps(catalog)
    if data.draw(st.booleans(), label="damage the TOML text"):
        text = damage(text, data)
    path = workdir / "catalog.toml"
    path.write_text(text, encoding="utf-8")
    code, output = validate(path)
    assert code in (0, 2), output
    assert "Traceback" not in output
    if code == 2:
        assert output.startswith("error:"), output
        assert output.count("error:") == 1, output
