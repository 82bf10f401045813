"""Every built-in partial model passes the public conformance suite (:mod:`modelassess.testing`)."""

from __future__ import annotations

from modelassess.registry import load_registry
from modelassess.testing import parametrize_with_checks

_REGISTRY = load_registry()
BUILTIN = [cls for _, cls in sorted(_REGISTRY.partial_models.items())
           if _REGISTRY.info(cls).distribution == "modelassess"]


def test_builtin_partial_models_are_found() -> None:
    assert len(BUILTIN) >= 1, "no built-in partial model is registered: is modelassess installed?"


@parametrize_with_checks(BUILTIN, registry=_REGISTRY)
def test_conformance(partial_model, check) -> None:
    check(partial_model)
