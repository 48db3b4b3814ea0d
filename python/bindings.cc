// The compiled core of the Python module `nullspace` (nullspace._nullspace);
// python/nullspace/ is the package around it (fit's options as a problem
// document, logging, the scikit-learn estimators).
//
// Every binding to the C++ library is in this file, so that a change of the
// library's API is adapted in one place. What crosses the boundary:
//
//   - Input arrays X, U, N (and the metrics' arrays) are read in place
//     when they are float64, C-contiguous and aligned: the library's
//     Dataset views their memory (datasets/data_matrix.h) and keeps the
//     arrays alive; other arrays are copied once, converting dtype and
//     layout in that same pass (numpy.copyto into the Dataset's memory).
//     traj and t are copied (n numbers each). Points to evaluate are read
//     in place when they are float64 and C-contiguous. Arrays read in place
//     must not be changed while fit runs (it runs without the GIL).
//   - Arrays returned (predictions, generated data sets) are numpy arrays
//     over memory allocated for them, never copied again.
//   - Solves, evaluations and simulations run with the GIL released. Models
//     are immutable after fit or load: evaluating models from several
//     Python threads at once is safe. Solves from several threads run one
//     at a time (each uses every core already).
//   - Progress lines (base/progress.h) go to the "nullspace" logger.
//   - InputError (bad input, base/error.h) becomes ValueError with the same
//     message the command line prints after "error: ".
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <sys/mman.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <mutex>
#include <regex>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "base/progress.h"
#include "solvers/linalg/blas.h"
#include <nullspace/base/error.h>
#include <nullspace/base/matrix.h>
#include <nullspace/datasets/dataset.h>
#include <nullspace/datasets/io/csv.h>
#include <nullspace/datasets/io/generate_spec_file.h>
#include <nullspace/datasets/metrics.h>
#include <nullspace/datasets/simulation/generate_flags.h>
#include <nullspace/datasets/simulation/generate_spec.h>
#include <nullspace/datasets/simulation/planar_arm.h>
#include <nullspace/datasets/simulation/policy_replay.h>
#include <nullspace/datasets/simulation/presets.h>
#include <nullspace/models/model_file.h>
#include <nullspace/problems/problem_file.h>
#include <nullspace/solvers/solve.h>

namespace py = pybind11;

namespace nullspace {

using internal::LimitBlasIdleSpinning;
using internal::SetProgressSink;

namespace {

// The names errors give to fit's options (the problem document built from
// them) and to its arrays (the data set).
constexpr char kOptionsPath[] = "options";
constexpr char kDataPath[] = "data";

[[noreturn]] void ArgumentError(const std::string& name,
                                const std::string& what) {
  throw py::value_error(name + ": " + what);
}

std::string ShapeText(const std::vector<py::ssize_t>& shape) {
  std::string text = "(";
  for (size_t i = 0; i < shape.size(); ++i) {
    text += (i > 0 ? ", " : "") + std::to_string(shape[i]);
  }
  return text + (shape.size() == 1 ? ",)" : ")");
}

std::vector<py::ssize_t> ShapeOf(const py::array& array) {
  return std::vector<py::ssize_t>(array.shape(), array.shape() + array.ndim());
}

// `object` as a numpy array (no copy when it is one) of real numbers.
py::array RealArray(py::handle object, const std::string& name) {
  py::array array = py::module_::import("numpy").attr("asarray")(object);
  const char kind = array.dtype().kind();
  if (kind != 'f' && kind != 'i' && kind != 'u' && kind != 'b') {
    ArgumentError(name, "must be an array of real numbers, not of dtype " +
                            py::str(array.dtype()).cast<std::string>());
  }
  if (kind == 'f' && array.dtype().itemsize() > 8) {
    ArgumentError(name,
                  "must be float64 (or convertible to it without loss), "
                  "not " +
                      py::str(array.dtype()).cast<std::string>());
  }
  return array;
}

// Checks the shape; -1 in `expected` matches any length. `described` names
// the dimensions, e.g. "(n, D)".
void CheckShape(const py::array& array, const std::string& name,
                const std::vector<py::ssize_t>& expected,
                const std::string& described) {
  bool ok = array.ndim() == static_cast<py::ssize_t>(expected.size());
  for (size_t i = 0; ok && i < expected.size(); ++i) {
    ok = expected[i] < 0 ||
         array.shape(static_cast<py::ssize_t>(i)) == expected[i];
  }
  if (!ok) {
    // "(n, D) = (1600, 3)", with … for the lengths that may be anything.
    std::string want = described;
    bool known = false;
    std::string lengths = "(";
    for (size_t i = 0; i < expected.size(); ++i) {
      known = known || expected[i] >= 0;
      lengths += (i > 0 ? ", " : "") +
                 (expected[i] >= 0 ? std::to_string(expected[i]) : "…");
    }
    if (known) want += " = " + lengths + (expected.size() == 1 ? ",)" : ")");
    ArgumentError(
        name, "must have shape " + want + ", not " + ShapeText(ShapeOf(array)));
  }
}

// Copies `array` into `out` (as many doubles as it has elements, row-major):
// numpy converts the dtype and layout in the same pass, so this is the one
// copy of the input.
void CopyInto(const py::array& array, double* out) {
  py::array_t<double> view(ShapeOf(array), out, py::capsule(out, [](void*) {}));
  py::module_::import("numpy").attr("copyto")(view, array,
                                              py::arg("casting") = "safe");
}

// Asks for transparent huge pages on the 2 MiB-aligned interior of a fresh
// allocation, before it is first written: a copy of a large input then
// takes ~500× fewer page faults (they cost more than the copy itself on a
// busy machine). Harmless where THP is off.
void PreferHugePages(double* data, int64_t count) {
  constexpr uintptr_t kHuge = uintptr_t{2} << 20;
  const uintptr_t begin = reinterpret_cast<uintptr_t>(data);
  const uintptr_t end = begin + static_cast<uintptr_t>(count) * sizeof(double);
  const uintptr_t first = (begin + kHuge - 1) & ~(kHuge - 1);
  const uintptr_t last = end & ~(kHuge - 1);
  if (last > first) {
    madvise(reinterpret_cast<void*>(first), last - first, MADV_HUGEPAGE);
  }
}

// Index "[i, j]" of flat element `k` of an array of `shape`.
std::string IndexText(int64_t k, const std::vector<py::ssize_t>& shape) {
  std::vector<int64_t> index(shape.size());
  for (size_t d = shape.size(); d-- > 0;) {
    index[d] = k % shape[d];
    k /= shape[d];
  }
  std::string text = "[";
  for (size_t d = 0; d < index.size(); ++d) {
    text += (d > 0 ? ", " : "") + std::to_string(index[d]);
  }
  return text + "]";
}

void CheckFinite(const double* values, int64_t count, const std::string& name,
                 const std::vector<py::ssize_t>& shape) {
  for (int64_t k = 0; k < count; ++k) {
    if (!std::isfinite(values[k])) {
      std::ostringstream value;
      value << values[k];
      ArgumentError(name + IndexText(k, shape),
                    "'" + value.str() + "' is not a finite number");
    }
  }
}

// Fills a fresh allocation of `count` doubles from `array` (checked to have
// as many elements): the one copy of the input, then every value finite.
void FillFrom(const py::array& array, const std::string& name, double* out,
              int64_t count) {
  PreferHugePages(out, count);
  if (count > 0) CopyInto(array, out);
  CheckFinite(out, count, name, ShapeOf(array));
}

// A real (rows × cols…) array-like argument into a row-major matrix with
// `rows` rows and the product of the other dimensions as columns.
RowMatrix MatrixArgument(py::handle object, const std::string& name,
                         const std::vector<py::ssize_t>& expected,
                         const std::string& described) {
  const py::array array = RealArray(object, name);
  CheckShape(array, name, expected, described);
  const py::ssize_t rows = array.ndim() > 0 ? array.shape(0) : 1;
  py::ssize_t cols = 1;
  for (py::ssize_t d = 1; d < array.ndim(); ++d) cols *= array.shape(d);
  RowMatrix out(rows, cols);
  FillFrom(array, name, out.data(), out.size());
  return out;
}

// True when numpy's `array` is native float64, C-contiguous and aligned:
// its memory reads as a RowMatrix's.
bool ReadableInPlace(const py::array& array) {
  constexpr int kAligned = py::detail::npy_api::NPY_ARRAY_ALIGNED_;
  return py::isinstance<py::array_t<double, py::array::c_style>>(array) &&
         (array.flags() & kAligned) != 0;
}

// Keeps `array` alive for as long as a data set's matrix views it; the
// last owner may be released on a thread without the GIL.
std::shared_ptr<const void> KeepAlive(const py::array& array) {
  return std::shared_ptr<const py::object>(new py::object(array),
                                           [](const py::object* held) {
                                             py::gil_scoped_acquire gil;
                                             delete held;
                                           });
}

// As MatrixArgument, as a data set's matrix: the array's own memory when
// ReadableInPlace (no copy; every value checked finite in place), else one
// converting copy.
DataMatrix DataArgument(py::handle object, const std::string& name,
                        const std::vector<py::ssize_t>& expected,
                        const std::string& described) {
  const py::array array = RealArray(object, name);
  if (!ReadableInPlace(array)) {
    return MatrixArgument(array, name, expected, described);
  }
  CheckShape(array, name, expected, described);
  const py::ssize_t rows = array.ndim() > 0 ? array.shape(0) : 1;
  py::ssize_t cols = 1;
  for (py::ssize_t d = 1; d < array.ndim(); ++d) cols *= array.shape(d);
  const double* values = static_cast<const double*>(array.data());
  CheckFinite(values, array.size(), name, ShapeOf(array));
  return DataMatrix::View(values, rows, cols, KeepAlive(array));
}

VectorXd VectorArgument(py::handle object, const std::string& name,
                        py::ssize_t size) {
  const py::array array = RealArray(object, name);
  CheckShape(array, name, {size}, "(n,)");
  VectorXd out(array.shape(0));
  FillFrom(array, name, out.data(), out.size());
  return out;
}

// Trajectory ids: integers, or floats with integer values.
std::vector<int64_t> TrajectoryIds(py::handle object, py::ssize_t n) {
  const py::array array = RealArray(object, "traj");
  CheckShape(array, "traj", {n}, "(n,)");
  std::vector<int64_t> ids(static_cast<size_t>(n));
  if (n == 0) return ids;
  const char kind = array.dtype().kind();
  if (kind == 'i' || kind == 'u' || kind == 'b') {
    py::array_t<int64_t> view(ShapeOf(array), ids.data(),
                              py::capsule(ids.data(), [](void*) {}));
    py::module_::import("numpy").attr("copyto")(view, array,
                                                py::arg("casting") = "unsafe");
    return ids;
  }
  const VectorXd values = VectorArgument(array, "traj", n);
  for (py::ssize_t i = 0; i < n; ++i) {
    if (values(i) != std::floor(values(i)) || std::fabs(values(i)) > 9.0e15) {
      std::ostringstream value;
      value << values(i);
      ArgumentError("traj[" + std::to_string(i) + "]",
                    "'" + value.str() + "' is not an integer id");
    }
    ids[static_cast<size_t>(i)] = static_cast<int64_t>(values(i));
  }
  return ids;
}

// fit's data set from its arrays (None: absent).
Dataset DatasetFromArrays(py::handle x, py::handle u, py::handle projection,
                          py::handle traj, py::handle t) {
  Dataset data;
  data.path = kDataPath;
  data.x = DataArgument(x, "X", {-1, -1}, "(n, D)");
  const py::ssize_t n = data.x.rows();
  const py::ssize_t dim = data.x.cols();
  if (dim < 1) ArgumentError("X", "must have at least one column (D ≥ 1)");
  if (n == 0) ThrowInputError(kDataPath, "no samples to learn from");
  data.dim = static_cast<int>(dim);
  if (!u.is_none()) data.u = DataArgument(u, "U", {n, dim}, "(n, D)");
  if (!projection.is_none()) {
    data.projection = DataArgument(projection, "N", {n, dim, dim}, "(n, D, D)");
  }
  if (!t.is_none()) data.t = VectorArgument(t, "t", n);
  if (!traj.is_none()) data.traj = TrajectoryIds(traj, n);
  return data;
}

// A problem document's text parsed as `nullspace solve` parses a problem
// file. The document is fit's options, so the messages name "options"
// without the line and column of the generated text.
ProblemSpec ParseOptions(const std::string& text) {
  try {
    return ParseProblem(text, kOptionsPath);
  } catch (const InputError& e) {
    static const std::regex position(std::string("^") + kOptionsPath +
                                     ":[0-9]+(:[0-9]+)?: ");
    throw InputError(
        std::regex_replace(e.what(), position, std::string(kOptionsPath) + ": ",
                           std::regex_constants::format_first_only));
  }
}

py::object JsonToPython(const nlohmann::json& json) {
  return py::module_::import("json").attr("loads")(json.dump());
}

// A learnt model with what fit reported; immutable once built.
struct Model {
  ModelFile file;
  std::string report;  // the solve report ("" for a loaded model)
  bool converged = true;
  std::vector<std::string> reconstruction_columns;  // euclid
  RowMatrix reconstruction;
};

// What a model computes at one point, by name: model.NAME(X) in Python,
// e.g. predict (a(x)) and potential (φ(x)). Component and constraint
// models add their outputs (projection, constraint, …) to this table.
struct ModelOutput {
  const char* name;
  bool (*offered)(const ModelFile& model);
  // The shape of one point's output ({} for a number).
  std::vector<py::ssize_t> (*shape)(const ModelFile& model);
  void (*evaluate)(const ModelFile& model, const double* x, double* out);
};

// A constraint model's N(x) (D×D) or rows A(x) (k×D) at one point, row
// major; NaN where the rows are rank deficient (reported as not finite).
// Form task needs J(x) per point and is not offered.
void ConstraintOutput(const ModelFile& m, const double* x, double* out,
                      bool rows) {
  RowMatrix value;
  const bool ok = rows ? m.constraint->Rows(x, nullptr, &value)
                       : m.constraint->Projection(x, nullptr, &value);
  const int64_t size = rows ? int64_t{m.constraint->rows()} * m.dim()
                            : int64_t{m.dim()} * m.dim();
  for (int64_t i = 0; i < size; ++i) {
    out[i] = ok ? value.data()[i] : std::numeric_limits<double>::quiet_NaN();
  }
}

bool OffersConstraint(const ModelFile& m) {
  return m.constraint != nullptr && !m.constraint->needs_task_jacobian();
}

const ModelOutput kModelOutputs[] = {
    // a(x) of a policy or potential model, v(x) of a component model.
    {"predict", [](const ModelFile& m) { return m.model != nullptr; },
     [](const ModelFile& m) { return std::vector<py::ssize_t>{m.dim()}; },
     [](const ModelFile& m, const double* x, double* out) {
       m.model->Evaluate(x, out);
     }},
    {"potential",
     [](const ModelFile& m) { return m.model && m.model->has_potential(); },
     [](const ModelFile&) { return std::vector<py::ssize_t>{}; },
     [](const ModelFile& m, const double* x, double* out) {
       *out = m.model->Potential(x);
     }},
    // N̂(x) = I − AᵀA of a constraint model, (D, D) per point.
    {"projection", OffersConstraint,
     [](const ModelFile& m) {
       return std::vector<py::ssize_t>{m.dim(), m.dim()};
     },
     [](const ModelFile& m, const double* x, double* out) {
       ConstraintOutput(m, x, out, false);
     }},
    // The k orthonormal constraint rows A(x), (k, D) per point.
    {"constraint", OffersConstraint,
     [](const ModelFile& m) {
       return std::vector<py::ssize_t>{m.constraint->rows(), m.dim()};
     },
     [](const ModelFile& m, const double* x, double* out) {
       ConstraintOutput(m, x, out, true);
     }},
};

// The model's type in its file: the policy's, or the constraint's.
std::string TypeOf(const ModelFile& file) {
  if (file.model) return file.model->type();
  if (file.constraint) return "rbf_constraint";
  return "none";
}

std::vector<std::string> OutputsOf(const ModelFile& file) {
  std::vector<std::string> names;
  for (const ModelOutput& output : kModelOutputs) {
    if (output.offered(file)) names.push_back(output.name);
  }
  return names;
}

const ModelOutput* FindOutput(const ModelFile& file, const std::string& name) {
  for (const ModelOutput& output : kModelOutputs) {
    if (name == output.name && output.offered(file)) return &output;
  }
  return nullptr;
}

// model.NAME(X): X is (n, D) or one point (D,); read in place when float64
// and C-contiguous, else converted once.
py::array EvaluateOutput(const Model& model, const ModelOutput& output,
                         py::handle points) {
  const int dim = model.file.dim();
  py::array raw = RealArray(points, "X");
  const bool single = raw.ndim() == 1;
  if (single) {
    CheckShape(raw, "X", {dim}, "(D,)");
  } else {
    CheckShape(raw, "X", {-1, dim}, "(n, D)");
  }
  using CArray = py::array_t<double, py::array::c_style | py::array::forcecast>;
  const CArray x = CArray::ensure(raw);  // no copy when already so
  if (!x) ArgumentError("X", "cannot be converted to float64");
  const int64_t n = single ? 1 : x.shape(0);
  CheckFinite(x.data(), x.size(), "X", ShapeOf(raw));
  std::vector<py::ssize_t> shape = output.shape(model.file);
  int64_t width = 1;
  for (const py::ssize_t s : shape) width *= s;
  if (!single) shape.insert(shape.begin(), n);
  py::array_t<double> out(shape);
  double* values = out.mutable_data();
  const double* in = x.data();
  int64_t bad = -1;
  {
    py::gil_scoped_release release;
    for (int64_t i = 0; i < n; ++i) {
      double* row = values + i * width;
      output.evaluate(model.file, in + i * dim, row);
      for (int64_t k = 0; k < width && bad < 0; ++k) {
        if (!std::isfinite(row[k])) bad = i;
      }
    }
  }
  if (bad >= 0) {
    ArgumentError(single ? "X" : "X[" + std::to_string(bad) + "]",
                  "the model's prediction is not finite here");
  }
  return std::move(out);
}

py::array EvaluateByName(const Model& model, const std::string& name,
                         py::handle x) {
  const ModelOutput* output = FindOutput(model.file, name);
  if (output == nullptr) {
    std::string offered;
    for (const std::string& o : OutputsOf(model.file)) {
      offered += (offered.empty() ? "" : ", ") + o;
    }
    throw py::value_error(std::string("this ") + ToString(model.file.method) +
                          " model (" + TypeOf(model.file) + ") has no " + name +
                          "; it offers " + offered);
  }
  return EvaluateOutput(model, *output, x);
}

// Arrays over matrices that `owner` keeps alive (no copy).
template <typename Owner, typename Scalar>
py::array View(const std::shared_ptr<Owner>& owner, const Scalar* data,
               std::vector<py::ssize_t> shape) {
  auto* keep = new std::shared_ptr<Owner>(owner);
  py::capsule base(
      keep, [](void* p) { delete static_cast<std::shared_ptr<Owner>*>(p); });
  return py::array_t<Scalar>(shape, data, base);
}

// A data set as a dict of numpy arrays over its own memory: x, u, N
// (n, D, D), a, v (raw presets: the true null-space part N a), phi, traj,
// t — those present.
py::dict DatasetToDict(Dataset data) {
  auto owner = std::make_shared<Dataset>(std::move(data));
  const Dataset& d = *owner;
  const py::ssize_t n = d.size();
  const py::ssize_t dim = d.dim;
  py::dict out;
  if (d.has_traj()) out["traj"] = View(owner, d.traj.data(), {n});
  if (d.has_t()) out["t"] = View(owner, d.t.data(), {n});
  out["x"] = View(owner, d.x.data(), {n, dim});
  if (d.has_u()) out["u"] = View(owner, d.u.data(), {n, dim});
  if (d.has_projection()) {
    out["N"] = View(owner, d.projection.data(), {n, dim, dim});
  }
  if (d.has_a()) out["a"] = View(owner, d.a.data(), {n, dim});
  if (d.has_v()) out["v"] = View(owner, d.v.data(), {n, dim});
  if (d.has_phi()) out["phi"] = View(owner, d.phi.data(), {n});
  return out;
}

std::shared_ptr<Model> ModelFromFile(ModelFile file) {
  auto model = std::make_shared<Model>();
  const nlohmann::json& training = file.training;
  if (training.is_object() && training.contains("converged") &&
      training["converged"].is_boolean()) {
    model->converged = training["converged"].get<bool>();
  }
  model->file = std::move(file);
  return model;
}

std::shared_ptr<Model> Fit(const std::string& problem, py::handle x,
                           py::handle u, py::handle projection, py::handle traj,
                           py::handle t, bool write_output) {
  const ProblemSpec spec = ParseOptions(problem);
  if (u.is_none()) ArgumentError("U", "is required to fit");
  const Dataset data = DatasetFromArrays(x, u, projection, traj, t);
  const DatasetRequirements required = RequirementsFor(spec);
  if (required.projection && !data.has_projection()) {
    ArgumentError("N", "is required by projection='known'");
  }
  if (required.traj && !data.has_traj()) {
    ArgumentError("traj", std::string("is required by method '") +
                              ToString(spec.method) +
                              "' (the trajectory id of every sample)");
  }
  SolveResult result;
  {
    py::gil_scoped_release release;
    // One solve at a time: each already uses every core (solver.threads),
    // and the library's solvers adjust process-wide OpenBLAS threading, so
    // two at once could round differently from one at a time.
    static std::mutex one_solve_at_a_time;
    std::lock_guard<std::mutex> lock(one_solve_at_a_time);
    result = Solve(spec, data);
    if (!spec.reconstructed.empty() && result.reconstruction.rows() > 0) {
      WriteCsv(spec.reconstructed, result.reconstruction_columns,
               result.reconstruction);
    }
    if (write_output) WriteModelFile(spec.output, result.model);
  }
  auto model = std::make_shared<Model>();
  model->file = std::move(result.model);
  model->report = std::move(result.report);
  model->converged = result.converged;
  model->reconstruction_columns = std::move(result.reconstruction_columns);
  model->reconstruction = std::move(result.reconstruction);
  return model;
}

// The metrics of docs/metrics.md on arrays.
double NupeOf(py::handle truth, py::handle estimate) {
  const DataMatrix a = DataArgument(truth, "truth", {-1, -1}, "(n, D)");
  const DataMatrix b =
      DataArgument(estimate, "estimate", {a.rows(), a.cols()}, "(n, D)");
  return Nupe(a, b);
}

double NcpeOf(py::handle truth, py::handle estimate, py::handle projection) {
  const DataMatrix a = DataArgument(truth, "truth", {-1, -1}, "(n, D)");
  const DataMatrix b =
      DataArgument(estimate, "estimate", {a.rows(), a.cols()}, "(n, D)");
  const DataMatrix n = DataArgument(
      projection, "N", {a.rows(), a.cols(), a.cols()}, "(n, D, D)");
  return Ncpe(a, b, n);
}

// Test hook (python/tests/test_no_copy.py): where fit's data set holds X,
// U and N — the arrays' own addresses when they were read in place.
py::dict DatasetAddresses(py::handle x, py::handle u, py::handle projection) {
  const Dataset data =
      DatasetFromArrays(x, u, projection, py::none(), py::none());
  py::dict out;
  auto address = [](const DataMatrix& m) {
    return reinterpret_cast<uintptr_t>(m.data());
  };
  out["X"] = address(data.x);
  if (data.has_u()) out["U"] = address(data.u);
  if (data.has_projection()) out["N"] = address(data.projection);
  return out;
}

double PotentialErrorOf(py::handle truth, py::handle estimate) {
  const VectorXd a = VectorArgument(truth, "truth", -1);
  const VectorXd b = VectorArgument(estimate, "estimate", a.size());
  return PotentialError(a, b);
}

// nullspace.generate(preset, **flags): `nullspace generate`'s presets and
// flags (datasets/simulation/generate_flags.h), the data set as a dict of
// arrays. `spec`: a generate spec file (--spec) instead of a preset.
py::dict Generate(const std::string& preset, const std::string& spec_path,
                  const GenerateFlags& flags) {
  Dataset data;
  std::string summary;
  {
    py::gil_scoped_release release;
    if (spec_path.empty()) {
      data = GenerateFromPreset(preset, flags, &summary);
    } else {
      std::string output;  // the spec's output key: not used here
      GenerateSpec spec = ReadGenerateSpecFile(spec_path, &output);
      ApplyGenerateFlags(flags, false, &spec);
      data = GenerateFromSpec(spec);
      summary = GenerateSummary(spec, data, spec_path);
    }
  }
  py::dict out = DatasetToDict(std::move(data));
  out["summary"] = summary;
  return out;
}

py::dict ReplayToDict(ReplayTrajectory replay) {
  auto owner = std::make_shared<ReplayTrajectory>(std::move(replay));
  const ReplayTrajectory& r = *owner;
  auto matrix = [&](const RowMatrix& m) {
    return View(owner, m.data(), {m.rows(), m.cols()});
  };
  py::dict out;
  out["t"] = View(owner, r.t.data(), {r.t.size()});
  out["q"] = matrix(r.q);
  out["qdot"] = matrix(r.qdot);
  out["points"] = matrix(r.points);
  out["target"] = matrix(r.target);
  out["task_error"] = View(owner, r.task_error.data(), {r.task_error.size()});
  out["null_action"] = matrix(r.null_action);
  return out;
}

// nullspace.simulate(model, …): `nullspace simulate`'s replays of the seed
// experiment's arm under a new task with the true policy, the model and no
// null-space policy, and how far they part.
py::dict Simulate(const std::shared_ptr<Model>& model,
                  const std::string& true_policy,
                  const std::vector<std::string>& tasks,
                  const std::vector<double>& start,
                  const std::vector<double>& hand_move, double duration,
                  double time_step, const std::string& force_weighting,
                  double task_tolerance) {
  SeedExperimentOptions seed;
  seed.potential = ParseSeedPotential(true_policy);
  const GenerateSpec spec = SeedExperimentSpec(seed);
  const PlanarArm arm(spec.link_lengths);
  const std::unique_ptr<Policy> truth = MakePolicy(spec.policy, arm.links());
  if (!model->file.model) {
    ArgumentError("model", std::string("is a ") + ToString(model->file.method) +
                               " model: simulate needs a policy a(x)");
  }
  if (model->file.dim() != arm.links()) {
    ArgumentError("model", "has dimension " +
                               std::to_string(model->file.dim()) +
                               " but the seed experiment's arm has " +
                               std::to_string(arm.links()) + " joints");
  }
  for (const std::string& task : tasks) {
    if (task != "rmrc" && task != "force") {
      ArgumentError("tasks",
                    "unknown task '" + task + "' (expected rmrc and/or force)");
    }
  }
  if (tasks.empty()) ArgumentError("tasks", "names no task");
  if (start.size() != 3) ArgumentError("start", "needs 3 joint angles");
  if (hand_move.size() != 2) ArgumentError("hand_move", "needs dx, dy");
  if (!(task_tolerance > 0.0)) ArgumentError("task_tolerance", "must be > 0");
  const FunctionPolicy learnt = PolicyFromModel(model->file.model);
  const int dim = arm.links();
  const FunctionPolicy no_policy(
      dim, [dim](const double*, double* a) { std::fill(a, a + dim, 0.0); }, {},
      "no null-space policy");
  ReplayOptions options;
  options.start = Eigen::Map<const Eigen::VectorXd>(start.data(), 3);
  options.hand_displacement = Eigen::Vector2d(hand_move[0], hand_move[1]);
  options.duration = duration;
  options.time_step = time_step;
  options.force.weighting = ParseForceWeighting(force_weighting);
  py::dict out;
  for (const std::string& task : tasks) {
    auto replay = task == "rmrc" ? ReplayRmrcTracking : ReplayForceTracking;
    ReplayTrajectory with_truth, with_learnt, with_none;
    {
      py::gil_scoped_release release;
      with_truth = replay(arm, *truth, options);
      try {
        with_learnt = replay(arm, learnt, options);
      } catch (const InputError& e) {
        ThrowInputError("model", std::string("the learnt policy: ") + e.what());
      }
      with_none = replay(arm, no_policy, options);
    }
    const ReplayComparison c = CompareReplays(with_truth, with_learnt);
    const ReplayComparison effect = CompareReplays(with_truth, with_none);
    py::dict run;
    run["rms_joint_difference"] = c.rms_joint_difference;
    run["max_joint_difference"] = c.max_joint_difference;
    run["final_joint_difference"] = c.final_joint_difference;
    run["max_task_error_true"] = c.max_task_error_truth;
    run["max_task_error_learnt"] = c.max_task_error_learnt;
    run["policy_effect_rms"] = effect.rms_joint_difference;
    run["policy_effect_max"] = effect.max_joint_difference;
    run["task_met"] = c.max_task_error_truth <= task_tolerance &&
                      c.max_task_error_learnt <= task_tolerance;
    run["true"] = ReplayToDict(std::move(with_truth));
    run["learnt"] = ReplayToDict(std::move(with_learnt));
    run["none"] = ReplayToDict(std::move(with_none));
    out[py::str(task)] = run;
  }
  return out;
}

}  // namespace
}  // namespace nullspace

PYBIND11_MODULE(_nullspace, m) {
  using namespace nullspace;
  m.doc() =
      "The compiled core of nullspace (see the package nullspace and "
      "docs/python.md).";
  // As the command line does: OpenBLAS' idle threads stop busy-waiting
  // after a short timeout (solvers/linalg/blas.h) instead of competing with the
  // solver's threads; unless OPENBLAS_THREAD_TIMEOUT is set.
  LimitBlasIdleSpinning();
  // Progress lines go to the "nullspace" logger (DEBUG while the work runs,
  // INFO for the last line), never to the terminal.
  SetProgressSink([](const std::string& line, bool last) {
    py::gil_scoped_acquire gil;
    try {
      py::module_::import("logging")
          .attr("getLogger")("nullspace")
          .attr(last ? "info" : "debug")(line);
    } catch (const py::error_already_set&) {
      // A failing log handler must not stop the solve.
    }
  });
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const InputError& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    }
  });

  py::class_<Model, std::shared_ptr<Model>>(
      m, "Model", "A learnt model (see nullspace.fit)")
      .def_property_readonly(
          "method",
          [](const Model& model) {
            return std::string(ToString(model.file.method));
          },
          "The method that learnt it (potential, integrate, policy, euclid)")
      .def_property_readonly(
          "projection_mode",
          [](const Model& model) { return ProjectionText(model.file); },
          "known or unknown: how the projection was treated in training")
      .def_property_readonly(
          "dim", [](const Model& model) { return model.file.dim(); },
          "The state dimension D")
      .def_property_readonly(
          "type", [](const Model& model) { return TypeOf(model.file); },
          "The model's type in the model file, e.g. rbf_potential")
      .def_property_readonly(
          "hyperparameters",
          [](const Model& model) {
            return JsonToPython(model.file.hyperparameters);
          },
          "The settings used, auto ones as chosen (a dict)")
      .def_property_readonly(
          "training",
          [](const Model& model) { return JsonToPython(model.file.training); },
          "What the solve reported, as stored in the model file (a dict)")
      .def_property_readonly(
          "report", [](const Model& model) { return model.report; },
          "The solve report `nullspace solve` prints ('' when loaded)")
      .def_property_readonly(
          "converged", [](const Model& model) { return model.converged; },
          "False when the solver stopped early")
      .def_property_readonly(
          "reconstruction",
          [](const std::shared_ptr<Model>& model) -> py::object {
            if (model->reconstruction.rows() == 0) return py::none();
            py::dict out;
            const RowMatrix& r = model->reconstruction;
            const py::ssize_t dim = model->file.dim();
            out["x"] =
                View(model, r.data(), {r.rows(), r.cols()})[py::make_tuple(
                    py::slice(0, r.rows(), 1), py::slice(0, dim, 1))];
            out["a"] =
                View(model, r.data(), {r.rows(), r.cols()})[py::make_tuple(
                    py::slice(0, r.rows(), 1), py::slice(dim, 2 * dim, 1))];
            out["table"] = View(model, r.data(), {r.rows(), r.cols()});
            out["columns"] = model->reconstruction_columns;
            return std::move(out);
          },
          "euclid: the per-point reconstruction (x, a, table, columns)")
      .def_property_readonly(
          "outputs", [](const Model& model) { return OutputsOf(model.file); },
          "The names of what model.NAME(X) computes for this model")
      .def("evaluate", &EvaluateByName, py::arg("name"), py::arg("X"),
           "model.evaluate('predict', X) is model.predict(X), etc.")
      .def(
          "predict",
          [](const Model& model, py::handle x) {
            return EvaluateByName(model, "predict", x);
          },
          py::arg("X"),
          "The policy a(x) at the rows of X: (n, D) → (n, D); (D,) → (D,)")
      .def(
          "potential",
          [](const Model& model, py::handle x) {
            return EvaluateByName(model, "potential", x);
          },
          py::arg("X"),
          "The potential φ(x) at the rows of X, (n,) (potential models)")
      .def(
          "projection",
          [](const Model& model, py::handle x) {
            return EvaluateByName(model, "projection", x);
          },
          py::arg("X"),
          "The projection N(x) at the rows of X, (n, D, D) (constraint "
          "models)")
      // model.NAME(X) for every other output in kModelOutputs.
      .def("__getattr__",
           [](const std::shared_ptr<Model>& model,
              const std::string& name) -> py::object {
             const ModelOutput* output = FindOutput(model->file, name);
             if (output == nullptr) {
               throw py::attribute_error("'Model' object has no attribute '" +
                                         name + "'");
             }
             return py::cpp_function(
                 [model, output](py::handle x) {
                   return EvaluateOutput(*model, *output, x);
                 },
                 py::arg("X"));
           })
      .def("__repr__",
           [](const Model& model) {
             return std::string("<nullspace.Model ") +
                    ToString(model.file.method) + " " + TypeOf(model.file) +
                    " D=" + std::to_string(model.file.dim()) + ">";
           })
      .def(py::pickle(
          [](const Model& model) {
            return py::make_tuple(ModelFileToJson(model.file).dump(),
                                  model.report, model.converged);
          },
          [](const py::tuple& state) {
            auto model = ModelFromFile(
                ParseModelFile(state[0].cast<std::string>(), "<pickle>"));
            model->report = state[1].cast<std::string>();
            model->converged = state[2].cast<bool>();
            return model;
          }))
      .def(
          "to_json",
          [](const Model& model) {
            return ModelFileToJson(model.file).dump(2);
          },
          "The model file's text")
      .def(
          "save",
          [](const Model& model, const std::string& path) {
            WriteModelFile(path, model.file);
          },
          py::arg("path"),
          "Writes the model file `nullspace solve` writes (atomically)");

  m.def(
      "load",
      [](const std::string& path) {
        return ModelFromFile(ReadModelFile(path));
      },
      py::arg("path"), "Reads a model file written by solve or Model.save");
  m.def(
      "from_json",
      [](const std::string& text, const std::string& name) {
        return ModelFromFile(ParseModelFile(text, name));
      },
      py::arg("text"), py::arg("name") = "<json>",
      "A model from a model file's text");
  m.def("fit", &Fit, py::arg("problem"), py::arg("X"), py::arg("U"),
        py::arg("N"), py::arg("traj"), py::arg("t"), py::arg("write_output"),
        "Solves the problem document `problem` on the arrays (use "
        "nullspace.fit)");
  m.def("_dataset_addresses", &DatasetAddresses, py::arg("X"), py::arg("U"),
        py::arg("N"),
        "Test hook: the addresses of fit's data set's X, U, N (the arrays' "
        "own when read in place)");
  m.def("nupe", &NupeOf, py::arg("truth"), py::arg("estimate"),
        "Normalised unconstrained policy error (docs/metrics.md)");
  m.def("ncpe", &NcpeOf, py::arg("truth"), py::arg("estimate"), py::arg("N"),
        "Normalised constrained policy error (docs/metrics.md)");
  py::class_<GenerateFlags>(m, "GenerateFlags",
                            "The flags of `nullspace generate` (None: not "
                            "given); use nullspace.generate")
      .def(py::init<>())
      .def_readwrite("potential", &GenerateFlags::potential)
      .def_readwrite("policy", &GenerateFlags::policy)
      .def_readwrite("seed", &GenerateFlags::seed)
      .def_readwrite("trajectories", &GenerateFlags::trajectories)
      .def_readwrite("steps", &GenerateFlags::steps)
      .def_readwrite("samples", &GenerateFlags::samples)
      .def_readwrite("noise", &GenerateFlags::noise)
      .def_readwrite("dt", &GenerateFlags::dt)
      .def_readwrite("links", &GenerateFlags::links)
      .def_readwrite("lengths", &GenerateFlags::lengths)
      .def_readwrite("dim", &GenerateFlags::dim)
      .def_readwrite("constraints", &GenerateFlags::constraints)
      .def_readwrite("constraint", &GenerateFlags::constraint)
      .def_readwrite("switch_rate", &GenerateFlags::switch_rate)
      .def_readwrite("rotation_rate", &GenerateFlags::rotation_rate)
      .def_readwrite("tracking", &GenerateFlags::tracking)
      .def_readwrite("target_speed", &GenerateFlags::target_speed)
      .def_readwrite("control", &GenerateFlags::control)
      .def_readwrite("weighting", &GenerateFlags::weighting)
      .def_readwrite("gravity", &GenerateFlags::gravity);
  m.def("generate", &Generate, py::arg("preset"), py::arg("spec"),
        py::arg("flags"), "Simulates a preset (use nullspace.generate)");
  m.def("simulate", &Simulate, py::arg("model"), py::arg("true_policy"),
        py::arg("tasks"), py::arg("start"), py::arg("hand_move"),
        py::arg("duration"), py::arg("time_step"), py::arg("force_weighting"),
        py::arg("task_tolerance"),
        "Replays the model on the seed arm (use nullspace.simulate)");
  m.def("potential_error", &PotentialErrorOf, py::arg("truth"),
        py::arg("estimate"),
        "RMS potential difference after the best constant offset");
}
