// gpcddp._uq: the uq module for Python (pybind11, NumPy arrays in and out). The Python-facing
// names and the output shapes are set in python/gpcddp/uq.py; this layer binds the C++ classes
// and releases the GIL around the numerical work.
#include <pybind11/eigen.h>
#include <pybind11/functional.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <boost/random/mersenne_twister.hpp>
#include <stdexcept>
#include <string>

#include "gpcddp/uq/uq.hpp"

namespace py = pybind11;
using namespace gpcddp::uq;
using RowMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

namespace {

PolynomialFamily familyNamed(const std::string& name, double alpha, double beta) {
  if (name == "hermite") return PolynomialFamily::hermite();
  if (name == "legendre") return PolynomialFamily::legendre();
  if (name == "laguerre") return PolynomialFamily::laguerre(alpha);
  if (name == "jacobi") return PolynomialFamily::jacobi(alpha, beta);
  throw std::invalid_argument("family is '" + name +
                              "': allowed hermite, legendre, laguerre, jacobi");
}

SparseSequence sequenceNamed(const std::string& name) {
  if (name == "nested") return SparseSequence::Nested;
  if (name == "gauss") return SparseSequence::Gauss;
  if (name == "clenshaw_curtis") return SparseSequence::ClenshawCurtis;
  throw std::invalid_argument("sequence is '" + name +
                              "': allowed nested, gauss, clenshaw_curtis");
}

// The model for PolynomialChaos::project: called with the GIL held, its result an M x q array.
BatchFunction pythonModel(const py::function& f) {
  return [f](const Eigen::MatrixXd& points) -> Eigen::MatrixXd {
    py::gil_scoped_acquire gil;
    const py::object out = f(RowMatrix(points));
    py::array_t<double, py::array::c_style | py::array::forcecast> values(out);
    if (values.ndim() == 1) {
      Eigen::MatrixXd m(values.shape(0), 1);
      for (py::ssize_t i = 0; i < values.shape(0); ++i) m(i, 0) = values.at(i);
      return m;
    }
    if (values.ndim() != 2)
      throw std::invalid_argument("f must return an array of shape (M,) or (M, q), returned " +
                                  std::to_string(values.ndim()) + " dimensions");
    Eigen::MatrixXd m(values.shape(0), values.shape(1));
    for (py::ssize_t i = 0; i < values.shape(0); ++i)
      for (py::ssize_t j = 0; j < values.shape(1); ++j) m(i, j) = values.at(i, j);
    return m;
  };
}

template <class Rule>
void bindRule(py::class_<Rule, QuadratureGrid>& c) {
  c.def_property_readonly(
      "germ_nodes", [](const QuadratureGrid& r) { return RowMatrix(r.nodes().transpose()); },
      "(Q, d) nodes in the germs' variables");
}

void bindRandomVariables(py::module_& m) {
  py::class_<RandomVariable>(m, "RandomVariable")
      .def_property_readonly("distribution", &RandomVariable::distributionName)
      .def_property_readonly("family", [](const RandomVariable& v) { return v.family().name(); })
      .def_property_readonly("mean", &RandomVariable::mean)
      .def_property_readonly("variance", &RandomVariable::variance)
      .def_property_readonly("offset", &RandomVariable::offset)
      .def_property_readonly("scale", &RandomVariable::scale)
      .def("quantile", py::vectorize(&RandomVariable::quantile), py::arg("u"))
      .def("germ_quantile", py::vectorize(&RandomVariable::germQuantile), py::arg("u"))
      .def("to_physical", py::vectorize(&RandomVariable::toPhysical), py::arg("xi"))
      .def(
          "sample",
          [](const RandomVariable& v, py::ssize_t n, std::uint64_t seed) {
            if (n < 0) throw std::invalid_argument("n must be >= 0");
            py::array_t<double> out(n);
            auto o = out.mutable_unchecked<1>();
            boost::random::mt19937_64 engine(seed);
            for (py::ssize_t i = 0; i < n; ++i) o(i) = v.sample(engine);
            return out;
          },
          py::arg("n"), py::arg("seed") = 0)
      .def("__repr__", [](const RandomVariable& v) {
        return "<RandomVariable " + v.distributionName() + " mean=" + py::repr(py::float_(v.mean())).cast<std::string>() +
               " variance=" + py::repr(py::float_(v.variance())).cast<std::string>() + ">";
      });
  m.def(
      "same_germ",
      [](const RandomVariable& a, const RandomVariable& b) { return a.family() == b.family(); },
      py::arg("a"), py::arg("b"));
  m.def("normal", &RandomVariable::normal, py::arg("mean"), py::arg("std"));
  m.def("uniform", &RandomVariable::uniform, py::arg("lower"), py::arg("upper"));
  m.def("beta", &RandomVariable::beta, py::arg("a"), py::arg("b"), py::arg("lower"),
        py::arg("upper"));
  m.def("gamma", &RandomVariable::gamma, py::arg("shape"), py::arg("scale"));
  m.def("lognormal", &RandomVariable::lognormal, py::arg("mu"), py::arg("sigma"));
  m.def("truncated_normal", &RandomVariable::truncatedNormal, py::arg("mean"), py::arg("std"),
        py::arg("lower"), py::arg("upper"));
  m.def("triangular", &RandomVariable::triangular, py::arg("lower"), py::arg("mode"),
        py::arg("upper"));
  m.def("weibull", &RandomVariable::weibull, py::arg("shape"), py::arg("scale"));
  m.def("empirical", &RandomVariable::empirical, py::arg("samples"));
}

void bindQuadrature(py::module_& m) {
  m.def(
      "gauss_rule",
      [](const std::string& family, int n, double alpha, double beta) {
        const PolynomialFamily f = familyNamed(family, alpha, beta);
        QuadratureRule r;
        {
          py::gil_scoped_release release;
          r = gaussQuadrature(f, n);
        }
        return py::make_tuple(Eigen::VectorXd(r.nodes), Eigen::VectorXd(r.weights));
      },
      py::arg("family"), py::arg("n"), py::arg("alpha") = 0.0, py::arg("beta") = 0.0);
  py::class_<QuadratureGrid>(m, "QuadratureGrid")
      .def_property_readonly("weights", &QuadratureGrid::weights)
      .def_property_readonly("size", &QuadratureGrid::size)
      .def_property_readonly("dimension", &QuadratureGrid::dimension)
      .def_property_readonly("description", &QuadratureGrid::description)
      .def(
          "physical_nodes",
          [](const QuadratureGrid& rule, const std::vector<RandomVariable>& inputs) {
            return RowMatrix(physicalNodes(rule, inputs));
          },
          py::arg("inputs"));
  py::class_<TensorQuadrature, QuadratureGrid> tensor(m, "TensorQuadrature");
  tensor.def(py::init([](const std::vector<RandomVariable>& inputs, std::vector<int> points) {
               py::gil_scoped_release release;
               return TensorQuadrature(germFamilies(inputs), points);
             }),
             py::arg("inputs"), py::arg("points"));
  bindRule(tensor);
  py::class_<SparseQuadrature, QuadratureGrid> sparse(m, "SparseQuadrature");
  sparse
      .def(py::init([](const std::vector<RandomVariable>& inputs, int level,
                       const std::string& sequence) {
             const SparseSequence s = sequenceNamed(sequence);
             py::gil_scoped_release release;
             return SparseQuadrature(germFamilies(inputs), level, s);
           }),
           py::arg("inputs"), py::arg("level"), py::arg("sequence") = "nested")
      .def_property_readonly("level", &SparseQuadrature::level)
      .def_property_readonly("exact_degree", &SparseQuadrature::exactDegree);
  bindRule(sparse);
}

void bindBasisAndChaos(py::module_& m) {
  m.def(
      "total_degree",
      [](int dimension, int degree) {
        return MultiIndexSet::totalDegree(dimension, degree).indices();
      },
      py::arg("dimension"), py::arg("degree"));
  py::class_<PolynomialBasis>(m, "PolynomialBasis")
      .def(py::init([](const std::vector<RandomVariable>& inputs, int degree) {
             return PolynomialBasis(germFamilies(inputs), degree);
           }),
           py::arg("inputs"), py::arg("degree"))
      .def_property_readonly("size", &PolynomialBasis::size)
      .def_property_readonly("degree", &PolynomialBasis::degree)
      .def_property_readonly("dimension", &PolynomialBasis::dimension)
      .def_property_readonly("norms", &PolynomialBasis::norms)
      .def_property_readonly("multi_indices",
                             [](const PolynomialBasis& b) { return b.multiIndices().indices(); })
      .def(
          "evaluate",
          [](const PolynomialBasis& b, const RowMatrix& germs) {
            if (germs.cols() != b.dimension())
              throw std::invalid_argument("germs must have " + std::to_string(b.dimension()) +
                                          " columns, has " + std::to_string(germs.cols()));
            RowMatrix out(germs.rows(), b.size());
            py::gil_scoped_release release;
            Eigen::VectorXd row(b.size());
            for (Eigen::Index i = 0; i < germs.rows(); ++i) {
              b.evaluate(germs.row(i).transpose(), row);
              out.row(i) = row.transpose();
            }
            return out;
          },
          py::arg("germs"));
  py::class_<PolynomialChaos>(m, "PolynomialChaos")
      .def(py::init<std::vector<RandomVariable>, int, Eigen::MatrixXd>(), py::arg("inputs"),
           py::arg("order"), py::arg("coefficients"))
      .def_static(
          "project",
          [](const py::function& f, std::vector<RandomVariable> inputs, int order,
             const QuadratureGrid* rule) {
            const BatchFunction model = pythonModel(f);
            py::gil_scoped_release release;
            return rule ? PolynomialChaos::project(model, std::move(inputs), order, *rule)
                        : PolynomialChaos::project(model, std::move(inputs), order);
          },
          py::arg("f"), py::arg("inputs"), py::arg("order"), py::arg("rule") = nullptr)
      .def_property_readonly("inputs", &PolynomialChaos::inputs)
      .def_property_readonly("order", &PolynomialChaos::order)
      .def_property_readonly("outputs", &PolynomialChaos::outputs)
      .def_property_readonly("coefficients", &PolynomialChaos::coefficients)
      .def_property_readonly("basis", &PolynomialChaos::basis, py::return_value_policy::copy)
      .def_property_readonly("mean", &PolynomialChaos::mean)
      .def_property_readonly("variance", &PolynomialChaos::variance)
      .def_property_readonly("covariance", &PolynomialChaos::covariance)
      .def_property_readonly("sobol_first", &PolynomialChaos::sobolFirst)
      .def_property_readonly("sobol_total", &PolynomialChaos::sobolTotal)
      .def(
          "evaluate",
          [](const PolynomialChaos& c, const RowMatrix& points) {
            py::gil_scoped_release release;
            return RowMatrix(c.evaluate(points));
          },
          py::arg("points"))
      .def(
          "to_germ",
          [](const PolynomialChaos& c, const RowMatrix& points) {
            return RowMatrix(c.toGerm(points));
          },
          py::arg("points"))
      .def(
          "to_physical",
          [](const PolynomialChaos& c, const RowMatrix& germs) {
            return RowMatrix(c.toPhysical(germs));
          },
          py::arg("germs"));
}

}  // namespace

PYBIND11_MODULE(_uq, m) {
  m.doc() = "gpcddp's generalized polynomial chaos (C++ core); use gpcddp.uq";
  bindRandomVariables(m);
  bindQuadrature(m);
  bindBasisAndChaos(m);
}
