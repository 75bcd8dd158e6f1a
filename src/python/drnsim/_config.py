"""Python keyword arguments and dicts -> the "key=value" overrides of a mission config
(docs/config.md; the same strings as ``drnsim run --set``).

- ``key=value``: the config key as is (``episodes=15``, ``cooperation="il"``).
- Nested sections (``radar``, ``mapping``, ``flight``, ``mab``) by a dict,
  ``radar={"noise": "off"}``, or by joining with an underscore, ``radar_noise="off"``,
  ``mapping_p_free=0.3`` (no top-level key starts with a section's name and "_").
- ``config`` may be a YAML file (str or path-like) or a dict of the same keys (dotted keys such
  as ``"radar.noise"`` are fine there).
- Values: bool -> true/false, numbers -> their repr, strings as they are.
"""

import math
import os

SECTIONS = ("radar", "mapping", "flight", "mab")


def _value(key, v):
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, float) and math.isinf(v):
        return "inf" if v > 0 else "-inf"
    if isinstance(v, (int, float)):
        return repr(v)
    if hasattr(v, "item") and not isinstance(v, str):  # a NumPy scalar
        return _value(key, v.item())
    if isinstance(v, str):
        return v
    raise ValueError(f"config key '{key}': got {v!r} ({type(v).__name__}), "
                     "expected a string, a number or a bool")


def _flatten(prefix, d, out):
    for k, v in d.items():
        key = f"{prefix}.{k}" if prefix else str(k)
        if isinstance(v, dict):
            _flatten(key, v, out)
        else:
            out.append(f"{key}={_value(key, v)}")


def _kwarg_key(name):
    head, sep, rest = name.partition("_")
    if sep and head in SECTIONS and rest:
        return f"{head}.{rest}"
    return name


def to_overrides(config, overrides):
    """(config_path, ["key=value", ...]) from ParallelEnv's / run's ``config`` and keywords;
    keywords come last, so they win over the dict."""
    path = ""
    sets = []
    if config is None:
        pass
    elif isinstance(config, dict):
        _flatten("", config, sets)
    elif isinstance(config, (str, os.PathLike)):
        path = os.fspath(config)
        if not path:
            raise ValueError("config: got an empty path, expected a YAML file, a dict or None")
    else:
        raise ValueError(f"config: got {type(config).__name__}, "
                         "expected a YAML file path, a dict of keys or None")
    for name, v in overrides.items():
        key = _kwarg_key(name)
        if isinstance(v, dict):
            _flatten(key, v, sets)
        else:
            sets.append(f"{key}={_value(key, v)}")
    return path, sets
