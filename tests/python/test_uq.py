"""gpcddp.uq from Python against independent truth: SciPy's Gauss rules and distributions,
closed-form moments, the Ishigami function's Sobol' indices, a brute-force Monte Carlo estimate."""

import math
import threading

import numpy as np
import pytest
import scipy.special
import scipy.stats

from gpcddp import uq


def test_gauss_rules_match_scipy_as_probability_weights():
    for n in (1, 5, 20):
        nodes, weights = uq.gauss_rule("hermite", n)
        ref_nodes, ref_weights = scipy.special.roots_hermitenorm(n)
        np.testing.assert_allclose(nodes, ref_nodes, rtol=1e-12, atol=1e-12)
        np.testing.assert_allclose(weights, ref_weights / math.sqrt(2 * math.pi), rtol=1e-11)
        nodes, weights = uq.gauss_rule("legendre", n)
        ref_nodes, ref_weights = scipy.special.roots_legendre(n)
        np.testing.assert_allclose(nodes, ref_nodes, atol=1e-14)
        np.testing.assert_allclose(weights, ref_weights / 2, rtol=1e-12)
        nodes, weights = uq.gauss_rule("laguerre", n, alpha=1.5)
        ref_nodes, ref_weights = scipy.special.roots_genlaguerre(n, 1.5)
        np.testing.assert_allclose(nodes, ref_nodes, rtol=1e-12)
        np.testing.assert_allclose(weights, ref_weights / math.gamma(2.5), rtol=1e-10)
        nodes, weights = uq.gauss_rule("jacobi", n, alpha=0.5, beta=2.0)
        ref_nodes, ref_weights = scipy.special.roots_jacobi(n, 0.5, 2.0)
        np.testing.assert_allclose(nodes, ref_nodes, atol=1e-13)
        np.testing.assert_allclose(weights, ref_weights / ref_weights.sum(), rtol=1e-11)
        assert weights.sum() == pytest.approx(1.0, abs=1e-14)


def test_random_variables_have_scipys_moments_and_quantiles():
    cases = [
        (uq.Normal(1.0, 0.5), scipy.stats.norm(1.0, 0.5)),
        (uq.Uniform(-1.0, 3.0), scipy.stats.uniform(-1.0, 4.0)),
        (uq.Beta(2.0, 3.0, 1.0, 5.0), scipy.stats.beta(2.0, 3.0, loc=1.0, scale=4.0)),
        (uq.Gamma(2.5, 0.4), scipy.stats.gamma(2.5, scale=0.4)),
        (uq.Lognormal(0.2, 0.3), scipy.stats.lognorm(0.3, scale=math.exp(0.2))),
        (uq.TruncatedNormal(0.0, 1.0, -1.0, 2.0), scipy.stats.truncnorm(-1.0, 2.0)),
        (uq.Triangular(0.0, 1.0, 4.0), scipy.stats.triang(0.25, loc=0.0, scale=4.0)),
        (uq.Weibull(1.5, 2.0), scipy.stats.weibull_min(1.5, scale=2.0)),
    ]
    u = np.array([0.01, 0.3, 0.5, 0.9])
    for variable, reference in cases:
        assert variable.mean == pytest.approx(reference.mean(), rel=1e-10)
        assert variable.variance == pytest.approx(reference.var(), rel=1e-9)
        np.testing.assert_allclose(variable.quantile(u), reference.ppf(u), rtol=1e-8)
        draws = variable.sample(20000, seed=3)
        assert draws.shape == (20000,)
        # A Kolmogorov-Smirnov test that a correct sampler fails with probability 1e-4.
        assert scipy.stats.kstest(draws, reference.cdf).pvalue > 1e-4
    empirical = uq.Empirical([1.0, 2.0, 2.0, 5.0])
    assert empirical.mean == pytest.approx(2.5)
    assert empirical.variance == pytest.approx(np.var([1.0, 2.0, 2.0, 5.0]))


def test_tensor_and_sparse_rules_integrate_in_physical_units():
    inputs = [uq.Normal(1.0, 2.0), uq.Uniform(0.0, 3.0)]
    tensor = uq.TensorQuadrature(inputs, [4, 3])
    assert tensor.size == 12 and tensor.nodes.shape == (12, 2)
    x = tensor.nodes
    # E[a^2 b] = (mean^2 + std^2) E[b] = 5 * 1.5.
    assert tensor.weights @ (x[:, 0] ** 2 * x[:, 1]) == pytest.approx(7.5, rel=1e-13)
    np.testing.assert_allclose(tensor.nodes[:, 0], 1.0 + 2.0 * tensor.germ_nodes[:, 0])
    sparse = uq.SparseQuadrature(inputs, 3)
    assert sparse.weights.sum() == pytest.approx(1.0, abs=1e-13)
    x = sparse.nodes  # exact to total degree 5: E[a^3 b^2] = (1 + 3 * 4) * 3
    assert sparse.weights @ (x[:, 0] ** 3 * x[:, 1] ** 2) == pytest.approx(39.0, rel=1e-12)
    assert sparse.size < uq.TensorQuadrature(inputs, 3).size * 2


def test_total_degree_basis():
    indices = uq.total_degree(2, 2)
    np.testing.assert_array_equal(indices, [[0, 0], [1, 0], [0, 1], [2, 0], [1, 1], [0, 2]])
    assert len(uq.total_degree(4, 3)) == math.comb(7, 3)
    basis = uq.PolynomialBasis([uq.Normal(0, 1), uq.Uniform(-1, 1)], 2)
    values = basis.evaluate(np.array([[0.5, 0.2]]))
    # He_2(0.5) = 0.25 - 1, P_1(0.2) = 0.2, P_2(0.2) = (3 * 0.04 - 1) / 2.
    np.testing.assert_allclose(values[0], [1, 0.5, 0.2, -0.75, 0.1, -0.44], atol=1e-15)
    np.testing.assert_allclose(basis.norms, [1, 1, 1 / 3, 2, 1 / 3, 1 / 5], rtol=1e-15)


def ishigami(x, a=7.0, b=0.1):
    return np.sin(x[:, 0]) + a * np.sin(x[:, 1]) ** 2 + b * x[:, 2] ** 4 * np.sin(x[:, 0])


def test_ishigami_chaos_matches_the_closed_form_indices():
    a, b, pi = 7.0, 0.1, math.pi
    v1 = 0.5 * (1 + b * pi**4 / 5) ** 2
    v2 = a * a / 8
    v13 = b * b * pi**8 * (1 / 18 - 1 / 50)
    variance = v1 + v2 + v13
    inputs = [uq.Uniform(-pi, pi)] * 3
    for quadrature in (None, "sparse"):
        pce = uq.PolynomialChaos.project(ishigami, inputs, 10, quadrature=quadrature)
        assert isinstance(pce.mean, float)
        assert pce.mean == pytest.approx(a / 2, abs=1e-6)
        assert pce.variance == pytest.approx(variance, rel=1e-3)
        np.testing.assert_allclose(pce.sobol_first, [v1 / variance, v2 / variance, 0], atol=2e-3)
        np.testing.assert_allclose(pce.sobol_total,
                                   [(v1 + v13) / variance, v2 / variance, v13 / variance],
                                   atol=2e-3)
        assert pce.sobol_first.shape == (3,)
    # The surrogate at new physical points against the function itself.
    rng = np.random.default_rng(5)
    x = rng.uniform(-pi, pi, size=(2000, 3))
    error = pce(x) - ishigami(x)
    assert np.sqrt(np.mean(error**2)) < 0.05 * math.sqrt(variance)
    assert pce(x[0]) == pytest.approx(pce(x[:1])[0])


def test_vector_model_covariance_against_monte_carlo():
    inputs = [uq.Normal(0.0, 1.0), uq.Lognormal(0.0, 0.25), uq.Beta(2.0, 2.0, -1.0, 1.0)]

    def model(x):
        return np.column_stack([x[:, 0] * x[:, 1], np.exp(0.3 * x[:, 2]) + x[:, 0]])

    pce = uq.PolynomialChaos.project(model, inputs, 5)
    assert pce.mean.shape == (2,) and pce.covariance.shape == (2, 2)
    assert pce.sobol_total.shape == (2, 3)
    samples = np.column_stack([v.sample(400000, seed=k) for k, v in enumerate(inputs)])
    y = model(samples)
    # Monte Carlo truth with a 5-sigma allowance for its own error.
    mc_mean = y.mean(axis=0)
    mc_se = y.std(axis=0) / math.sqrt(len(y))
    assert np.all(np.abs(pce.mean - mc_mean) < 5 * mc_se)
    np.testing.assert_allclose(pce.covariance, np.cov(y.T), rtol=0.02, atol=0.01)
    # Cov(y1, y2) = E[x1^2] E[x2] (x1, x3 independent) exactly: exp(sigma^2 / 2).
    assert pce.covariance[0, 1] == pytest.approx(math.exp(0.25**2 / 2), rel=1e-8)


def test_errors_are_python_exceptions_naming_the_argument():
    with pytest.raises(ValueError, match="std"):
        uq.Normal(0.0, -1.0)
    with pytest.raises(TypeError, match="mean"):
        uq.Normal("0", 1.0)
    with pytest.raises(ValueError, match="family"):
        uq.gauss_rule("chebyshev", 3)
    with pytest.raises(ValueError, match="n must be >= 1"):
        uq.gauss_rule("hermite", 0)
    with pytest.raises(ValueError, match="order"):
        uq.PolynomialChaos.project(lambda x: x[:, 0], [uq.Normal(0, 1)], -1)
    with pytest.raises(TypeError, match="inputs\\[1\\]"):
        uq.PolynomialChaos.project(lambda x: x[:, 0], [uq.Normal(0, 1), 3.0], 2)
    with pytest.raises(ValueError, match="f must return"):
        uq.PolynomialChaos.project(lambda x: x[:1, 0], [uq.Normal(0, 1)], 2)
    with pytest.raises(ValueError, match="non-finite"):
        uq.PolynomialChaos.project(lambda x: np.where(x[:, 0] > 0, np.inf, 0.0), [uq.Normal(0, 1)], 2)
    with pytest.raises(ZeroDivisionError):  # the model's own exception reaches the caller
        uq.PolynomialChaos.project(lambda x: 1 / 0, [uq.Normal(0, 1)], 2)
    with pytest.raises(ValueError, match="level"):
        uq.SparseQuadrature([uq.Normal(0, 1)], 13)
    pce = uq.PolynomialChaos.project(lambda x: x[:, 0], [uq.Normal(0, 1)], 1)
    with pytest.raises(ValueError, match="columns"):
        pce(np.zeros((2, 3)))


def test_projections_run_in_threads_without_the_gil():
    inputs = [uq.Uniform(-math.pi, math.pi)] * 3
    results = [None] * 4

    def work(i):
        results[i] = uq.PolynomialChaos.project(ishigami, inputs, 8).mean

    threads = [threading.Thread(target=work, args=(i,)) for i in range(4)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert all(r == results[0] for r in results)


def test_what_a_new_user_tried():
    normal = uq.Normal(0.0, 1.0)

    class ModelError(ValueError):
        pass

    def failing(x):
        raise ModelError("the model's own message")

    with pytest.raises(ModelError, match="the model's own message"):
        uq.PolynomialChaos.project(failing, normal, 2)
    with pytest.raises(TypeError, match="real numbers"):
        uq.PolynomialChaos.project(lambda x: x[:, 0] + 1j, normal, 2)
    # A rule over other germs is refused; one too small for the order warns.
    with pytest.raises(ValueError, match="another germ"):
        uq.PolynomialChaos.project(lambda x: x[:, 0] ** 2, uq.Uniform(-1, 1), 2,
                                   quadrature=uq.TensorQuadrature(normal, 5))
    with pytest.warns(UserWarning, match="aliased"):
        uq.PolynomialChaos.project(lambda x: x[:, 0] ** 4, normal, 4,
                                   quadrature=uq.SparseQuadrature(normal, 1))
    # Same germ, other parameters: the rule is the input's own.
    pce = uq.PolynomialChaos.project(lambda x: x[:, 0] ** 2, uq.Normal(3.0, 2.0), 2,
                                     quadrature=uq.TensorQuadrature(normal, 3))
    assert pce.mean == pytest.approx(13.0, rel=1e-13)
    # One input: a 1-D array is M points, a scalar one point.
    np.testing.assert_allclose(pce(np.array([0.0, 1.0, 2.0])), [0.0, 1.0, 4.0], atol=1e-12)
    assert pce(2.0) == pytest.approx(4.0)
    with pytest.raises(ValueError, match="seed must be >= 0"):
        normal.sample(3, seed=-1)
    with pytest.raises(TypeError, match="n must be an integer"):
        normal.sample(True)
    np.testing.assert_array_equal(normal.sample(5, seed=4), normal.sample(8, seed=4)[:5])
    with pytest.raises(ValueError, match="takes no alpha"):
        uq.gauss_rule("hermite", 2, alpha=5)
    with pytest.raises(TypeError, match="points must be an integer"):
        uq.TensorQuadrature(normal, 3.0)
    with pytest.raises(TypeError, match="lower"):
        uq.TruncatedNormal(0, 1, "-1", 2)
    with pytest.raises(ValueError, match="sparse rule"):
        uq.PolynomialChaos.project(lambda x: x[:, 0], [normal] * 6, 8)
    with pytest.raises(ValueError, match="norm overflows"), pytest.warns(UserWarning):
        uq.PolynomialChaos.project(lambda x: x[:, 0], normal, 175,
                                   quadrature=uq.SparseQuadrature(normal, 2))
    with pytest.raises(ValueError, match="variance"):
        uq.Uniform(-1e308, 1e308)
    assert uq.Normal(np.array(1.0), 1).mean == 1.0
    assert "variance=9.99999999999999" in repr(uq.Normal(0, 1e-7))  # not 0.000000
