"""gpcddp: optimal control under parametric uncertainty (generalized polynomial chaos + DDP).

Submodules: ``gpcddp.uq`` (random inputs, Gauss and sparse quadrature, polynomial chaos).
"""

from . import uq  # noqa: F401

__all__ = ["uq"]
