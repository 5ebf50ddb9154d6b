"""The library's tangent plane, angle helpers and grid rule (python/src/geometry.cpp) with numpy's
conventions: any ArrayLike argument, numbers and arrays broadcast against each other, the result
in their shape (a float when every argument is a number). The C++ functions take 1-D float64
arrays; this module only converts and reshapes."""
from __future__ import annotations

from typing import Any, Callable, Optional, Tuple, Union

import numpy as np

from . import _core
from ._core import TangentPlane

FloatOrArray = Union[float, np.ndarray]


def _description(function: Callable[..., Any]) -> str:
    """The C++ docstring without nanobind's signature line (its types are the 1-D arrays)."""
    text = function.__doc__ or ""
    return text.split("\n\n", 1)[1] if text.startswith(function.__name__ + "(") else text


def _as_float(value: Any, argument: str) -> np.ndarray:
    try:
        return np.asarray(value, dtype=np.float64)
    except (TypeError, ValueError) as error:
        raise TypeError(f"{argument}: expected numbers ({error})") from None


def _elementwise(function: Callable[..., Any], names: Tuple[str, ...], values: Tuple[Any, ...]):
    arrays = [_as_float(v, n) for v, n in zip(values, names)]
    try:
        arrays = np.broadcast_arrays(*arrays)
    except ValueError:
        shapes = ", ".join(f"{n} {a.shape}" for n, a in zip(names, arrays))
        raise ValueError(f"shapes that do not broadcast: {shapes}") from None
    shape = arrays[0].shape
    result = function(*(np.ascontiguousarray(a).reshape(-1) for a in arrays))

    def shaped(out: np.ndarray) -> FloatOrArray:
        return float(out[0]) if shape == () else out.reshape(shape)

    return tuple(shaped(r) for r in result) if isinstance(result, tuple) else shaped(result)


def _arguments(name: str, names: Tuple[str, ...], values: Tuple[Any, ...],
               named: dict) -> Tuple[Any, ...]:
    """The arguments in order, given by position or by name."""
    given = list(values) + [named.pop(n) for n in names[len(values):] if n in named]
    if named or len(given) != len(names):
        raise TypeError(f"{name}() takes the arguments ({', '.join(names)})")
    return tuple(given)


def _broadcasting(function: Callable[..., Any], *names: str) -> Callable[..., FloatOrArray]:
    def elementwise(*values: Any, **named: Any) -> FloatOrArray:
        return _elementwise(function, names, _arguments(function.__name__, names, values, named))

    elementwise.__name__ = elementwise.__qualname__ = function.__name__
    elementwise.__doc__ = f"{function.__name__}({', '.join(names)}): {_description(function)}"
    return elementwise


angle_difference_deg = _broadcasting(_core.angle_difference_deg, "to_deg", "from_deg")
angle_difference_rad = _broadcasting(_core.angle_difference_rad, "to_rad", "from_rad")
wrap_pi = _broadcasting(_core.wrap_pi, "angle_rad")
wrap_360 = _broadcasting(_core.wrap_360, "degrees")
wrap_180 = _broadcasting(_core.wrap_180, "degrees")


def _broadcasting_method(method: Callable[..., Any], *names: str) -> Callable[..., Any]:
    def elementwise(self: TangentPlane, *values: Any, **named: Any) -> Tuple[FloatOrArray, ...]:
        return _elementwise(lambda a, b: method(self, a, b), names,
                            _arguments(method.__name__, names, values, named))

    elementwise.__name__ = method.__name__
    elementwise.__qualname__ = f"TangentPlane.{method.__name__}"
    elementwise.__doc__ = f"{method.__name__}({', '.join(names)}): {_description(method)}"
    return elementwise


TangentPlane.forward = _broadcasting_method(TangentPlane.forward, "lat_deg", "lon_deg")
TangentPlane.reverse = _broadcasting_method(TangentPlane.reverse, "north_m", "east_m")


def _vector(value: Any, argument: str) -> np.ndarray:
    array = np.ascontiguousarray(_as_float(value, argument))
    if array.ndim != 1:
        raise TypeError(f"{argument}: expected a 1-D array of numbers, got shape {array.shape}")
    return array


def resample(times_s: Any, values: Any, grid_times_s: Any, kind: str = "linear",
             max_gap_s: Optional[float] = None) -> np.ndarray:
    arrays = (_vector(times_s, "times_s"), _vector(values, "values"),
              _vector(grid_times_s, "grid_times_s"))
    if max_gap_s is None:  # the C++ default (jaia_aie/grid_defaults.hpp), the configuration's
        return _core.resample(*arrays, kind)
    return _core.resample(*arrays, kind, float(max_gap_s))


resample.__doc__ = ("resample(times_s, values, grid_times_s, kind='linear', max_gap_s=None): " +
                    _description(_core.resample) + " max_gap_s None: the default configuration's "
                    "(Config(None).max_gap_s).")
