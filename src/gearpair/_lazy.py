"""Package attributes that import their module on first use (keeps start-up instant)."""

from importlib import import_module


def lazy_exports(package: str, namespace: dict, exports: dict):
    """``__getattr__`` and ``__dir__`` for ``package`` whose names ``exports`` maps to modules."""

    def __getattr__(name):
        if name in exports:
            value = getattr(import_module(f".{exports[name]}", package), name)
            namespace[name] = value
            return value
        raise AttributeError(f"module {package!r} has no attribute {name!r}")

    def __dir__():
        return sorted(set(namespace) | set(exports))

    return __getattr__, __dir__
