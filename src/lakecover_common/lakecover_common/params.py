"""Parameter tables: one declaration serves the ROS node (descriptors), the CLI and validation."""

from __future__ import annotations

import math
import sys
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import yaml

from lakecover_common.errors import LakecoverError


@dataclass(frozen=True)
class ParamSpec:
    """One parameter: name, default (its type is the parameter's type), text and limits.

    ``low``/``high`` bound numbers (``open_low``/``open_high`` exclude the bound itself);
    ``choices`` lists the allowed values (strings, or numbers such as the ±1 of a sign). A float
    must be finite, unless it is NaN and so is the default (:attr:`nan_allowed`).
    """

    name: str
    default: bool | int | float | str
    description: str
    low: float | None = None
    high: float | None = None
    open_low: bool = False
    open_high: bool = False
    choices: tuple[str | float, ...] = ()

    def check(self, value: Any) -> Any:
        """``value`` converted to this parameter's type, or LakecoverError saying why not."""
        kind = type(self.default)
        if kind is bool:
            if not isinstance(value, bool):
                raise LakecoverError(f'{self.name} must be true or false, got {value!r}')
        elif kind is int:
            if isinstance(value, bool) or not isinstance(value, int):
                raise LakecoverError(f'{self.name} must be an integer, got {value!r}')
            if not -(2**63) <= value < 2**63:  # a ROS parameter's integer is an int64
                raise LakecoverError(f'{self.name} must be a 64-bit integer, got one beyond it')
        elif kind is float:
            if isinstance(value, bool) or not isinstance(value, (int, float)):
                raise LakecoverError(f'{self.name} must be a number, got {value!r}')
            if isinstance(value, int) and abs(value) > sys.float_info.max:  # float() would raise OverflowError
                raise LakecoverError(f'{self.name} must be a finite number, got an integer beyond any float')
            value = float(value)
            if not math.isfinite(value) and not (math.isnan(value) and self.nan_allowed):
                raise LakecoverError(f'{self.name} must be a finite number, got {value}')
        elif not isinstance(value, str):
            raise LakecoverError(f'{self.name} must be a string, got {value!r}')
        if self.choices and value not in self.choices:
            raise LakecoverError(f'{self.name} must be one of {", ".join(map(str, self.choices))}, got {value!r}')
        if kind in (int, float) and not (isinstance(value, float) and math.isnan(value)):  # NaN: nan_allowed
            if self.low is not None and (value < self.low or (self.open_low and value == self.low)):
                raise LakecoverError(f'{self.name} must be {">" if self.open_low else ">="} {self.low}, got {value}')
            if self.high is not None and (value > self.high or (self.open_high and value == self.high)):
                raise LakecoverError(f'{self.name} must be {"<" if self.open_high else "<="} {self.high}, got {value}')
        return value

    @property
    def nan_allowed(self) -> bool:
        """NaN is a value only where it is the default (the "not given" of a start, say); infinity never is."""
        return isinstance(self.default, float) and math.isnan(self.default)


def validate(specs: Sequence[ParamSpec], values: Mapping[str, Any]) -> dict[str, Any]:
    """Defaults overlaid with checked ``values``; unknown names are an error."""
    by_name = {s.name: s for s in specs}
    unknown = sorted(set(values) - set(by_name))
    if unknown:
        raise LakecoverError(f'unknown parameter(s): {", ".join(unknown)}')
    out = {s.name: s.default for s in specs}
    out.update({k: by_name[k].check(v) for k, v in values.items()})
    return out


def load_ros_params(path: str | Path, node_name: str) -> dict[str, Any]:
    """The ``ros__parameters`` of ``node_name`` in a ROS 2 parameters YAML file.

    Accepts the node name with or without a leading slash and the ``/**`` wildcard, as
    ``--params-file`` does.
    """
    try:
        data = yaml.safe_load(Path(path).read_text(encoding='utf-8'))
    except (OSError, yaml.YAMLError) as exc:
        raise LakecoverError(f'cannot read parameters file {path}: {exc}') from exc
    except UnicodeDecodeError:
        raise LakecoverError(f'{path} is not a ROS 2 parameters file (not UTF-8 text)') from None
    except ValueError as exc:  # an integer past Python's digit limit for int()
        raise LakecoverError(f'cannot read parameters file {path}: {exc}') from None
    if not isinstance(data, dict):
        raise LakecoverError(f'{path} is not a ROS 2 parameters file')
    merged: dict[str, Any] = {}
    for key in ('/**', '**', node_name, '/' + node_name.lstrip('/')):
        section = data.get(key)
        if isinstance(section, dict):
            values = section.get('ros__parameters') or {}
            if not isinstance(values, dict):
                raise LakecoverError(f'{path}: ros__parameters of {key} must be a mapping of names to values')
            merged.update(values)
    if not merged and not any(k in data for k in ('/**', '**', node_name, '/' + node_name)):
        raise LakecoverError(f'{path} has no section for node {node_name}')
    return merged
