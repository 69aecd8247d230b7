"""Generalized polynomial chaos in physical units (the C++ gpcddp::uq module).

Random inputs (each with its gPC germ: Hermite for the normal, Legendre for the uniform, Jacobi
for the beta, Laguerre for the gamma, Stieltjes families for the others)::

    Normal(mean, std)            Uniform(lower, upper)         Beta(a, b, lower=0, upper=1)
    Gamma(shape, scale=1)        Lognormal(mu, sigma)          TruncatedNormal(mean, std, lower, upper)
    Triangular(lower, mode, upper)  Weibull(shape, scale)      Empirical(samples)

Quadrature: ``gauss_rule(family, n, alpha=0, beta=0)`` -> (nodes, weights), probability weights
(summing to 1) of the family's density; ``TensorQuadrature(inputs, points)`` and
``SparseQuadrature(inputs, level, sequence="nested")`` over the inputs' germs, with
``germ_nodes``, ``nodes`` (physical, (Q, d)) and ``weights``.

Bases: ``total_degree(dimension, degree)`` -> (K+1, d) multi-indices in graded order;
``PolynomialBasis(inputs, degree)``.

Chaos: ``pce = PolynomialChaos.project(f, inputs, order, quadrature=None)`` calls ``f`` once with
every node at once, ``x`` of shape (M, d) in physical units, and takes (M,) or (M, q) back;
``pce.mean``, ``pce.variance``, ``pce.covariance``, ``pce.sobol_first``, ``pce.sobol_total``,
``pce(x)`` at new physical points. Scalar models give scalar moments and (d,) indices.

Errors are ValueError (a bad value, named) or TypeError (a bad type).
"""

import numbers
import warnings

import numpy as np

from . import _uq

__all__ = [
    "RandomVariable", "Normal", "Uniform", "Beta", "Gamma", "Lognormal", "TruncatedNormal",
    "Triangular", "Weibull", "Empirical", "gauss_rule", "TensorQuadrature", "SparseQuadrature",
    "total_degree", "PolynomialBasis", "PolynomialChaos",
]

RandomVariable = _uq.RandomVariable
_raw_sample = RandomVariable.sample


def _sample(self, n, seed=0):
    """n draws (Boost's 64-bit Mersenne twister seeded with seed >= 0: the same numbers every
    run, a prefix of a larger draw with the same seed)."""
    return _raw_sample(self, _integer("n", n, 0), _integer("seed", seed, 0))


RandomVariable.sample = _sample


def _real(name, value):
    if isinstance(value, np.ndarray) and value.ndim == 0:
        value = value[()]
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, numbers.Real):
        raise TypeError(f"{name} must be a real number, is {type(value).__name__}")
    value = float(value)
    if np.isnan(value):
        raise ValueError(f"{name} must not be NaN")
    return value


def _number(name, value):
    value = _real(name, value)
    if not np.isfinite(value):
        raise ValueError(f"{name} must be finite, is {value}")
    return value


def _integer(name, value, lowest):
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, numbers.Integral):
        raise TypeError(f"{name} must be an integer, is {type(value).__name__}")
    if value < lowest:
        raise ValueError(f"{name} must be >= {lowest}, is {value}")
    return int(value)


def _checked(name, make, *values):
    try:
        return make(*values)
    except ValueError as error:  # the C++ message, with the Python name of the call
        raise ValueError(f"{name}: {error}") from None


def Normal(mean, std):
    """Normal(mean, std), std >= 0 (0: a deterministic value). Germ: Hermite, N(0, 1)."""
    return _checked("Normal", _uq.normal, _number("mean", mean), _number("std", std))


def Uniform(lower, upper):
    """Uniform on [lower, upper], lower <= upper. Germ: Legendre, U[-1, 1]."""
    return _checked("Uniform", _uq.uniform, _number("lower", lower), _number("upper", upper))


def Beta(a, b, lower=0.0, upper=1.0):
    """Beta(a, b) on [lower, upper]: density t^(a-1) (1-t)^(b-1) / B(a, b) of the scaled variable."""
    return _checked("Beta", _uq.beta, _number("a", a), _number("b", b), _number("lower", lower),
                    _number("upper", upper))


def Gamma(shape, scale=1.0):
    """Gamma(shape, scale), both > 0. Germ: Laguerre(shape - 1)."""
    return _checked("Gamma", _uq.gamma, _number("shape", shape), _number("scale", scale))


def Lognormal(mu, sigma):
    """log(x) ~ Normal(mu, sigma), sigma in (0, 2]."""
    return _checked("Lognormal", _uq.lognormal, _number("mu", mu), _number("sigma", sigma))


def TruncatedNormal(mean, std, lower, upper):
    """Normal(mean, std) conditioned on [lower, upper] (at most one bound infinite)."""
    return _checked("TruncatedNormal", _uq.truncated_normal, _number("mean", mean),
                    _number("std", std), _real("lower", lower), _real("upper", upper))


def Triangular(lower, mode, upper):
    """Triangular on [lower, upper] with its mode, lower <= mode <= upper, lower < upper."""
    return _checked("Triangular", _uq.triangular, _number("lower", lower), _number("mode", mode),
                    _number("upper", upper))


def Weibull(shape, scale):
    """Weibull(shape k in [0.5, 50], scale > 0)."""
    return _checked("Weibull", _uq.weibull, _number("shape", shape), _number("scale", scale))


def Empirical(samples):
    """The samples' distribution (each value with weight 1/N): at least two distinct values."""
    values = np.asarray(samples, dtype=float).ravel()
    return _checked("Empirical", _uq.empirical, values.tolist())


def gauss_rule(family, n, alpha=0.0, beta=0.0):
    """The n-point Gauss rule of a family's probability density: (nodes, weights).

    family: "hermite" (N(0, 1)), "legendre" (U[-1, 1]), "laguerre" (x^alpha e^-x / Gamma(alpha+1)),
    "jacobi" ((1-x)^alpha (1+x)^beta, normalized). Weights sum to 1; exact to degree 2n - 1.
    """
    if not isinstance(family, str):
        raise TypeError(f"family must be a string, is {type(family).__name__}")
    alpha, beta = _number("alpha", alpha), _number("beta", beta)
    takes = {"hermite": (), "legendre": (), "laguerre": ("alpha",), "jacobi": ("alpha", "beta")}
    for name, value in (("alpha", alpha), ("beta", beta)):
        if value != 0.0 and name not in takes.get(family, ("alpha", "beta")):
            raise ValueError(f"gauss_rule: the {family} family takes no {name}")
    return _checked("gauss_rule", _uq.gauss_rule, family, _integer("n", n, 1), alpha, beta)


def _inputs(inputs):
    if isinstance(inputs, RandomVariable):
        return [inputs]
    try:
        inputs = list(inputs)
    except TypeError:
        raise TypeError("inputs must be a RandomVariable or a sequence of them") from None
    if not inputs:
        raise ValueError("inputs must not be empty")
    for k, v in enumerate(inputs):
        if not isinstance(v, RandomVariable):
            raise TypeError(f"inputs[{k}] must be a RandomVariable, is {type(v).__name__}")
    return inputs


class _Rule:
    """A quadrature rule over the inputs' germs: germ_nodes, nodes (physical) and weights."""

    def __init__(self, rule, inputs):
        self._rule = rule
        self.inputs = inputs

    germ_nodes = property(lambda self: self._rule.germ_nodes)
    weights = property(lambda self: self._rule.weights)
    size = property(lambda self: self._rule.size)
    dimension = property(lambda self: self._rule.dimension)
    description = property(lambda self: self._rule.description)

    @property
    def nodes(self):
        """(Q, d) nodes in physical units."""
        return self._rule.physical_nodes(self.inputs)


class TensorQuadrature(_Rule):
    """Tensor-product Gauss rule: points per input (an int, or one per input)."""

    def __init__(self, inputs, points):
        inputs = _inputs(inputs)
        if isinstance(points, numbers.Integral) and not isinstance(points, (bool, np.bool_)):
            points = [int(points)] * len(inputs)
        elif isinstance(points, (numbers.Number, str, bytes)) or not hasattr(points, "__iter__"):
            raise TypeError(f"points must be an integer or one integer per input, is "
                            f"{type(points).__name__}")
        points = [_integer(f"points[{k}]", p, 1) for k, p in enumerate(points)]
        if len(points) != len(inputs):
            raise ValueError(f"points must have one entry per input ({len(inputs)}), has "
                             f"{len(points)}")
        super().__init__(_checked("TensorQuadrature", _uq.TensorQuadrature, inputs, points), inputs)
        self.points = points
        self.exact_degree = 2 * min(points) - 1  # in every input


class SparseQuadrature(_Rule):
    """Smolyak sparse grid of a level (1..12), exact to total degree 2 level - 1.

    sequence: "nested" (Genz-Keister / Gauss-Patterson where they exist), "gauss",
    "clenshaw_curtis".
    """

    def __init__(self, inputs, level, sequence="nested"):
        inputs = _inputs(inputs)
        if not isinstance(sequence, str):
            raise TypeError(f"sequence must be a string, is {type(sequence).__name__}")
        super().__init__(_checked("SparseQuadrature", _uq.SparseQuadrature, inputs,
                                  _integer("level", level, 1), sequence), inputs)
        self.level = level
        self.exact_degree = 2 * level - 1  # total degree


def total_degree(dimension, degree):
    """The multi-indices {i : |i| <= degree} in graded order, shape (K+1, dimension)."""
    return _uq.total_degree(_integer("dimension", dimension, 1), _integer("degree", degree, 0))


class PolynomialBasis:
    """The total-degree basis of the inputs' germ families; evaluate(germs) -> (M, K+1)."""

    def __init__(self, inputs, degree):
        self._basis = _checked("PolynomialBasis", _uq.PolynomialBasis, _inputs(inputs),
                               _integer("degree", degree, 0))

    size = property(lambda self: self._basis.size)
    degree = property(lambda self: self._basis.degree)
    dimension = property(lambda self: self._basis.dimension)
    norms = property(lambda self: self._basis.norms)
    multi_indices = property(lambda self: self._basis.multi_indices)

    def evaluate(self, germs):
        germs = np.atleast_2d(np.asarray(germs, dtype=float))
        return _checked("PolynomialBasis.evaluate", self._basis.evaluate, germs)


class PolynomialChaos:
    """A chaos of a model of the inputs in physical units (see the module's documentation)."""

    def __init__(self, chaos, scalar):
        self._chaos = chaos
        self._scalar = scalar

    @classmethod
    def project(cls, f, inputs, order, quadrature=None):
        """Galerkin projection of f on the total-degree basis of `order`.

        quadrature: None (tensor Gauss, order + 1 points per input), "tensor", "sparse" (level
        order + 1), or a TensorQuadrature / SparseQuadrature over the same inputs.
        """
        if not callable(f):
            raise TypeError("f must be callable: f(x) with x of shape (M, d)")
        inputs = _inputs(inputs)
        order = _integer("order", order, 0)
        rule = cls._rule(quadrature, inputs, order)
        scalar, raised = [], []

        def model(x):
            try:
                y = f(x)
            except BaseException as error:  # re-raised as it is once C++ has unwound
                raised.append(error)
                raise
            y = np.asarray(y)
            if y.dtype.kind not in "fiu":
                raise TypeError(f"f must return real numbers, returned dtype {y.dtype}")
            y = y.astype(float, copy=False)
            if y.ndim not in (1, 2) or y.shape[0] != x.shape[0]:
                raise ValueError(f"f must return shape ({x.shape[0]},) or ({x.shape[0]}, q) for x "
                                 f"of shape {x.shape}, returned {y.shape}")
            scalar.append(y.ndim == 1)
            return y

        try:
            chaos = _checked("PolynomialChaos.project", _uq.PolynomialChaos.project, model,
                             inputs, order, rule)
        except BaseException:
            if raised:
                raise raised[0] from None
            raise
        return cls(chaos, scalar[0])

    @staticmethod
    def _rule(quadrature, inputs, order):
        if quadrature is None or quadrature == "tensor":
            return TensorQuadrature(inputs, order + 1)._rule
        if quadrature == "sparse":
            if order + 1 > 12:
                raise ValueError(f"order {order}: a sparse rule (level order + 1) reaches order 11 "
                                 "at most; use a tensor rule")
            return SparseQuadrature(inputs, order + 1)._rule
        if isinstance(quadrature, _Rule):
            if quadrature.dimension != len(inputs):
                raise ValueError(f"quadrature has dimension {quadrature.dimension}, inputs "
                                 f"{len(inputs)}")
            for k, (a, b) in enumerate(zip(quadrature.inputs, inputs)):
                if not _uq.same_germ(a, b):
                    raise ValueError(f"quadrature: its input {k} has another germ than inputs[{k}] "
                                     f"({a.family} vs {b.family}, or other parameters): build the "
                                     "rule over the same inputs")
            if quadrature.exact_degree < 2 * order:
                warnings.warn(f"quadrature is exact to degree {quadrature.exact_degree}, below the "
                              f"2 * order = {2 * order} a projection needs: the coefficients are "
                              "aliased", stacklevel=3)
            return quadrature._rule
        raise ValueError("quadrature must be None, 'tensor', 'sparse' or a TensorQuadrature / "
                         f"SparseQuadrature, is {quadrature!r}")

    def _out(self, values):
        return values[0] if self._scalar else values

    order = property(lambda self: self._chaos.order)
    inputs = property(lambda self: self._chaos.inputs)
    coefficients = property(lambda self: self._out(self._chaos.coefficients))
    multi_indices = property(lambda self: self._chaos.basis.multi_indices)
    mean = property(lambda self: self._out(self._chaos.mean))
    variance = property(lambda self: self._out(self._chaos.variance))
    covariance = property(lambda self: self._chaos.covariance)
    sobol_first = property(lambda self: self._out(self._chaos.sobol_first))
    sobol_total = property(lambda self: self._out(self._chaos.sobol_total))

    def __call__(self, x):
        """The surrogate at physical points x: shape (M, d), (d,) for one point, and for one input
        also a scalar or (M,) of M points."""
        x = np.asarray(x, dtype=float)
        d = len(self.inputs)
        single = x.ndim == 0 or (x.ndim == 1 and d > 1)
        if d == 1 and x.ndim <= 1:
            points = x.reshape(-1, 1)
        else:
            points = np.atleast_2d(x)
        y = _checked("PolynomialChaos", self._chaos.evaluate, points)
        if self._scalar:
            y = y[:, 0]
        return y[0] if single else y

    def to_germ(self, x):
        return _checked("PolynomialChaos.to_germ", self._chaos.to_germ, np.atleast_2d(x))

    def to_physical(self, xi):
        return _checked("PolynomialChaos.to_physical", self._chaos.to_physical, np.atleast_2d(xi))
