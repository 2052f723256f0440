"""Writing a tomllib document back as TOML, for the test scripts that edit scenarios
(check-reference-snippets.py, mutate-scenarios.py): top-level values first, then one table per
top-level table, every other value inline. nan and inf are written as TOML's nan and inf."""
import json
import math
import re


def value(v):
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, int):
        return str(v)
    if isinstance(v, float):
        if math.isnan(v):
            return "nan"
        if math.isinf(v):
            return "inf" if v > 0 else "-inf"
        return repr(v)
    if isinstance(v, str):
        return json.dumps(v)  # a TOML basic string is JSON's string syntax for these characters
    if isinstance(v, list):
        return "[" + ", ".join(value(x) for x in v) + "]"
    if isinstance(v, dict):
        return "{ " + ", ".join(f"{key(k)} = {value(x)}" for k, x in v.items()) + " }"
    raise TypeError(type(v))


def key(k):
    return k if re.fullmatch(r"[A-Za-z0-9_-]+", k) else json.dumps(k)


def text(doc):
    lines = [f"{key(k)} = {value(v)}" for k, v in doc.items() if not isinstance(v, dict)]
    for k, v in doc.items():
        if isinstance(v, dict):
            lines.append(f"\n[{key(k)}]")
            lines += [f"{key(kk)} = {value(vv)}" for kk, vv in v.items()]
    return "\n".join(lines) + "\n"
