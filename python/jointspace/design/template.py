"""A robot family as a DH table with named parameters: the designs a sweep builds."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

from ..exceptions import JointspaceError
from ..robot import Robot

#: The fields of a DH row that may name a parameter instead of holding a number.
PARAMETER_FIELDS = ("a", "alpha", "d", "theta", "m")


@dataclass(frozen=True)
class DhTemplate:
    """DH rows (as ``Robot.from_dh`` takes them) in which ``a``, ``alpha``, ``d``, ``theta``,
    ``m`` and either end of ``qlim`` may be the name of a parameter (a string, optionally with
    a leading ``-``); calling the template with the parameters builds the robot. It pickles by
    reference to this module, so Dask workers can build the designs themselves.

    ``DhTemplate([{"a": "l1", "alpha": 0, "d": 0, "theta": 0}, ...])(l1=0.7)``
    """

    rows: tuple[Mapping[str, Any], ...]
    convention: str = "standard"
    name: str = "design"

    def __post_init__(self) -> None:
        object.__setattr__(self, "rows", tuple(dict(r) for r in self.rows))

    @property
    def parameters(self) -> list[str]:
        """The names the rows refer to, in order of first use."""
        names: list[str] = []
        for row in self.rows:
            for value in _fields(row):
                if isinstance(value, str) and value.lstrip("-") not in names:
                    names.append(value.lstrip("-"))
        return names

    def __call__(self, **params: float) -> Robot:
        missing = [p for p in self.parameters if p not in params]
        if missing:
            raise JointspaceError(f"design template needs the parameters {missing}; got {sorted(params)}")
        rows = [_substitute(row, params) for row in self.rows]
        label = ", ".join(f"{k}={v:g}" for k, v in params.items())
        return Robot.from_dh(rows, self.convention, name=f"{self.name} ({label})")


def _fields(row: Mapping[str, Any]) -> list[Any]:
    values = [row.get(f) for f in PARAMETER_FIELDS]
    qlim = row.get("qlim")
    if isinstance(qlim, Sequence) and not isinstance(qlim, str):
        values.extend(qlim)
    return values


def _value(value: Any, params: Mapping[str, float]) -> Any:
    if not isinstance(value, str):
        return value
    sign, name = (-1.0, value[1:]) if value.startswith("-") else (1.0, value)
    return sign * float(params[name])


def _substitute(row: Mapping[str, Any], params: Mapping[str, float]) -> dict[str, Any]:
    out = {k: (_value(v, params) if k in PARAMETER_FIELDS else v) for k, v in row.items()}
    if "qlim" in out:
        out["qlim"] = [_value(v, params) for v in out["qlim"]]
    return out
