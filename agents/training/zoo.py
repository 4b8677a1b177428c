"""The rl-zoo3 string forms, parsed safely (no ``eval``).

rl-zoo3 writes Python expressions in its YAML files (``policy_kwargs: "dict(net_arch=[64, 64],
activation_fn=nn.Tanh)"``) and evaluates them with ``eval``. Here they are parsed by
:func:`parse_python_literal`, which allows literals, ``dict(name=value, ...)`` and a short list of
torch names only; :func:`to_zoo_string` writes them back in the same form.
"""

from __future__ import annotations

import ast
import importlib
from typing import Any

__all__ = ["TORCH_NAMES", "TorchName", "UsageError", "parse_python_literal", "plain", "resolve_torch_names", "to_zoo_string",
           "torch_names_in"]

# names allowed in policy_kwargs strings (``dict(activation_fn=nn.Tanh)``), resolved lazily
TORCH_NAMES: dict[str, tuple[str, str]] = {
    **{f"nn.{n}": ("torch.nn", n) for n in ("ReLU", "Tanh", "ELU", "LeakyReLU", "GELU", "SiLU", "Sigmoid", "Softplus", "Identity")},
    **{f"optim.{n}": ("torch.optim", n) for n in ("Adam", "AdamW", "RMSprop", "SGD")},
}


class UsageError(ValueError):
    """Invalid argument or configuration: reported as ``train.py: error: ...``, exit code 2."""


class TorchName(str):
    """A whitelisted torch name (``nn.Tanh``) kept as text in the config, resolved when building the model."""

    def resolve(self) -> Any:
        mod, attr = TORCH_NAMES[str(self)]
        return getattr(importlib.import_module(mod), attr)


def _canonical_torch_name(dotted: str) -> str | None:
    for prefix in ("torch.", "th."):
        if dotted.startswith(prefix):
            dotted = dotted[len(prefix):]
            break
    if dotted.startswith("nn.") or dotted.startswith("optim."):
        return dotted if dotted in TORCH_NAMES else None
    return None


def parse_python_literal(text: str, key: str) -> Any:
    """Parse an rl-zoo3 Python-expression string without ``eval``.

    Allowed: literals (numbers, strings, booleans, None, lists, tuples, dicts), ``dict(k=v, ...)``,
    unary minus, and the torch names ``nn.ReLU``/``nn.Tanh``/... and ``optim.Adam``/... (also with a
    ``th.`` or ``torch.`` prefix), which are kept as :class:`TorchName`.
    """
    try:
        tree = ast.parse(text.strip(), mode="eval")
    except SyntaxError as exc:
        raise UsageError(f"{key}: cannot parse {text!r}: {exc.msg}") from None

    def dotted(node: ast.AST) -> str | None:
        if isinstance(node, ast.Name):
            return node.id
        if isinstance(node, ast.Attribute):
            base = dotted(node.value)
            return None if base is None else f"{base}.{node.attr}"
        return None

    def ev(node: ast.AST) -> Any:
        if isinstance(node, ast.Constant):
            return node.value
        if isinstance(node, (ast.List, ast.Tuple)):
            vals = [ev(e) for e in node.elts]
            return vals if isinstance(node, ast.List) else tuple(vals)
        if isinstance(node, ast.Dict):
            if any(k is None for k in node.keys):
                raise UsageError(f"{key}: '**' is not allowed in {text!r}")
            return {ev(k): ev(v) for k, v in zip(node.keys, node.values, strict=True)}
        if isinstance(node, ast.Call) and isinstance(node.func, ast.Name) and node.func.id == "dict":
            if node.args or any(kw.arg is None for kw in node.keywords):
                raise UsageError(f"{key}: only dict(name=value, ...) is allowed in {text!r}")
            return {kw.arg: ev(kw.value) for kw in node.keywords}
        if isinstance(node, ast.UnaryOp) and isinstance(node.op, (ast.USub, ast.UAdd)):
            v = ev(node.operand)
            if isinstance(v, (int, float)) and not isinstance(v, bool):
                return -v if isinstance(node.op, ast.USub) else v
        name = dotted(node)
        if name is not None:
            canon = _canonical_torch_name(name)
            if canon is not None:
                return TorchName(canon)
            if name in ("true", "false"):
                return name == "true"
        allowed = ", ".join(sorted(TORCH_NAMES))
        raise UsageError(f"{key}: unsupported expression {ast.unparse(node)!r} in {text!r} "
                         f"(allowed: literals, dict(name=value, ...), and the names {allowed})")

    return ev(tree.body)


def torch_names_in(obj: Any) -> Any:
    """Turn strings naming whitelisted torch objects (in YAML mappings) into :class:`TorchName`."""
    if isinstance(obj, dict):
        return {k: torch_names_in(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return type(obj)(torch_names_in(v) for v in obj)
    if isinstance(obj, str) and not isinstance(obj, TorchName):
        canon = _canonical_torch_name(obj)
        if canon is not None:
            return TorchName(canon)
    return obj


def resolve_torch_names(obj: Any) -> Any:
    """A copy with every :class:`TorchName` replaced by the torch object it names."""
    if isinstance(obj, TorchName):
        return obj.resolve()
    if isinstance(obj, dict):
        return {k: resolve_torch_names(v) for k, v in obj.items()}
    if isinstance(obj, list):
        return [resolve_torch_names(v) for v in obj]
    if isinstance(obj, tuple):
        return tuple(resolve_torch_names(v) for v in obj)
    return obj


def to_zoo_string(obj: Any) -> str:
    """Inverse of :func:`parse_python_literal` for dicts: ``dict(net_arch=[64, 64], activation_fn=nn.Tanh)``."""
    if isinstance(obj, TorchName):
        return str(obj)
    if isinstance(obj, dict):
        if all(isinstance(k, str) and k.isidentifier() for k in obj):
            return "dict(" + ", ".join(f"{k}={to_zoo_string(v)}" for k, v in obj.items()) + ")"
        return "{" + ", ".join(f"{to_zoo_string(k)}: {to_zoo_string(v)}" for k, v in obj.items()) + "}"
    if isinstance(obj, list):
        return "[" + ", ".join(to_zoo_string(v) for v in obj) + "]"
    if isinstance(obj, tuple):
        return "(" + ", ".join(to_zoo_string(v) for v in obj) + ("," if len(obj) == 1 else "") + ")"
    return repr(obj)


def plain(obj: Any) -> Any:
    """YAML/JSON-safe copy (TorchName -> str, tuple -> list, numpy scalars -> Python numbers)."""
    if isinstance(obj, str):  # also TorchName and torch's TorchVersion
        return str(obj)
    if isinstance(obj, dict):
        return {str(k): plain(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [plain(v) for v in obj]
    if hasattr(obj, "item") and callable(obj.item):  # numpy scalars
        return obj.item()
    return obj
