"""The distribution interface and the validation shared by every distribution.

:class:`Distribution` is what samplers and sensitivity designs consume: an
immutable specification with a vectorised inverse CDF.  The individual
distributions live in :mod:`modelassess.uncertainty.distributions`.
"""

from __future__ import annotations

import math
from abc import ABC, abstractmethod
from collections.abc import Sequence
from typing import Any, ClassVar

import numpy as np
from numpy.typing import ArrayLike

from modelassess.errors import UserError

__all__ = ["Distribution", "DistributionError"]


class DistributionError(UserError, ValueError):
    """An invalid distribution specification.

    A :class:`ValueError` for library callers and a :class:`~modelassess.errors.UserError`
    (clear message, no traceback) when it comes from a catalog.
    """


def real_number(kind: str, field: str, value: Any, *, finite: bool = True) -> float:
    """``value`` as a float, or a :class:`DistributionError` naming ``field``."""
    if isinstance(value, bool) or not isinstance(value, int | float | np.integer | np.floating):
        raise DistributionError(f"{kind}: {field!r} must be a number", expected="a real number", found=value)
    number = float(value)
    if math.isnan(number) or (finite and math.isinf(number)):
        raise DistributionError(f"{kind}: {field!r} must be finite", expected="a finite number", found=number)
    return number


def positive_number(kind: str, field: str, value: Any) -> float:
    """``value`` as a float > 0, or a :class:`DistributionError` naming ``field``."""
    number = real_number(kind, field, value)
    if number <= 0:
        raise DistributionError(f"{kind}: {field!r} must be positive", expected=f"{field} > 0", found=number)
    return number


def number_list(kind: str, field: str, value: Any) -> tuple[float, ...]:
    """``value`` as a non-empty tuple of finite floats, or a :class:`DistributionError` naming ``field``."""
    if isinstance(value, str | bytes) or not isinstance(value, Sequence | np.ndarray) or len(value) == 0:
        raise DistributionError(
            f"{kind}: {field!r} must be a non-empty list", expected="a list of numbers", found=value
        )
    return tuple(real_number(kind, field, v) for v in value)


def ordered_bounds(kind: str, lower: float, upper: float) -> None:
    """Raise a :class:`DistributionError` unless ``lower < upper``."""
    if not lower < upper:
        raise DistributionError(
            f"{kind}: 'lower' must be below 'upper'", expected="lower < upper", found={"lower": lower, "upper": upper}
        )


class Distribution(ABC):
    """A marginal distribution of one uncertain parameter (immutable, hashable, picklable).

    The constructor arguments are the keys of the catalog table; they are
    available as :attr:`parameters` (``Normal(mean=90, sd=12).parameters["mean"]``),
    while :meth:`mean` and :meth:`std` are the moments of the variable.
    """

    name: ClassVar[str]
    """The name used in catalogs (``distribution = "<name>"``)."""

    __slots__ = ("_parameters",)
    _parameters: dict[str, Any]

    def _store(self, **parameters: Any) -> None:
        object.__setattr__(self, "_parameters", parameters)

    def __setattr__(self, key: str, value: Any) -> None:
        raise AttributeError(f"{type(self).__name__} is immutable")

    def __repr__(self) -> str:
        args = ", ".join(f"{k}={v!r}" for k, v in self._parameters.items())
        return f"{type(self).__name__}({args})"

    def __eq__(self, other: object) -> bool:
        return isinstance(other, Distribution) and type(other) is type(self) and other._parameters == self._parameters

    def __hash__(self) -> int:
        return hash((type(self), tuple(self._parameters.items())))

    def __reduce__(self) -> tuple[Any, ...]:  # constructors take the parameters in stored order
        return type(self), tuple(self._parameters.values())

    @property
    def parameters(self) -> dict[str, Any]:
        """The constructor arguments (a copy), as given after validation."""
        return dict(self._parameters)

    @property
    @abstractmethod
    def frozen(self) -> Any:
        """The equivalent frozen :mod:`scipy.stats` distribution."""

    def ppf(self, u: ArrayLike) -> np.ndarray:
        """Inverse CDF (quantile function), element-wise for ``u`` in [0, 1]."""
        return np.asarray(self.frozen.ppf(u), dtype=float)

    def mean(self) -> float:
        """Expected value of the variable."""
        return float(self.frozen.mean())

    def std(self) -> float:
        """Standard deviation of the variable."""
        return float(self.frozen.std())

    def to_table(self) -> dict[str, Any]:
        """The catalog inline table that :func:`from_table` turns back into this distribution."""
        items = {k: list(v) if isinstance(v, tuple) else v for k, v in self._parameters.items() if v is not None}
        return {"distribution": self.name, **items}
