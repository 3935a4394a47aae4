// gleanmer_vp._golden: the golden model (GoldenMap) for the Python package. Arrays in and out
// are numpy arrays; the library's input errors become _golden.InputError (a ValueError) and a
// map that outgrows its capacity _golden.MapFullError, which the package re-raises as its own.

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "gleanmer/gmmap/errors.h"
#include "gleanmer/scenarios/builtin_scenarios.h"
#include "gleanmer/scenarios/input_error.h"
#include "golden_map.h"

namespace py = pybind11;
namespace gm = gleanmer::gmmap;
namespace gs = gleanmer::scenarios;
using gleanmer::python::GoldenMap;
using gleanmer::python::GoldenOptions;

namespace {

template <class T>
py::array_t<T> zeros(std::vector<py::ssize_t> shape) {
  py::array_t<T> a(shape);
  std::fill(a.mutable_data(), a.mutable_data() + a.size(), T{});
  return a;
}

// The map's Gaussians as arrays of one row per Gaussian, in R-tree leaf order.
py::dict gaussianArrays(const GoldenMap& map) {
  const std::vector<gleanmer::python::GaussianRecord> records = map.gaussians();
  const auto n = static_cast<py::ssize_t>(records.size());
  auto means = zeros<float>({n, 3});
  auto cov = zeros<double>({n, 3, 3});
  auto boxes = zeros<float>({n, 2, 3});
  auto weights = zeros<float>({n});
  auto counts = zeros<std::uint32_t>({n});
  auto is_free = zeros<bool>({n});
  auto near_obs = zeros<bool>({n});
  auto m = means.mutable_unchecked<2>();
  auto c = cov.mutable_unchecked<3>();
  auto b = boxes.mutable_unchecked<3>();
  auto w = weights.mutable_unchecked<1>();
  auto k = counts.mutable_unchecked<1>();
  auto f = is_free.mutable_unchecked<1>();
  auto o = near_obs.mutable_unchecked<1>();
  for (py::ssize_t i = 0; i < n; ++i) {
    const gm::Gaussian& g = records[static_cast<std::size_t>(i)].gaussian;
    const gm::Box3& box = records[static_cast<std::size_t>(i)].box;
    // Covariance = L L^T, in double so that the product adds no rounding of its own.
    const double l[3][3] = {{g.chol.l00, 0.0, 0.0},
                            {g.chol.l10, g.chol.l11, 0.0},
                            {g.chol.l20, g.chol.l21, g.chol.l22}};
    for (int r = 0; r < 3; ++r) {
      m(i, r) = g.mean[r];
      b(i, 0, r) = box.lo[r];
      b(i, 1, r) = box.hi[r];
      for (int s = 0; s < 3; ++s) {
        double sum = 0.0;
        for (int j = 0; j < 3; ++j)
          sum += l[r][j] * l[s][j];
        c(i, r, s) = sum;
      }
    }
    w(i) = g.w;
    k(i) = g.n;
    f(i) = g.is_free;
    o(i) = g.near_obs;
  }
  py::dict d;
  d["means"] = means;
  d["covariances"] = cov;
  d["boxes"] = boxes;
  d["weights"] = weights;
  d["counts"] = counts;
  d["free"] = is_free;
  d["near_obstacle"] = near_obs;
  return d;
}

py::dict sizeDict(const gm::MapSize& s) {
  py::dict d;
  d["occupied_gaussians"] = s.occupied;
  d["free_gaussians"] = s.free;
  d["rtree_nodes"] = s.rtree_nodes;
  d["rtree_entries"] = s.rtree_entries;
  d["rtree_height"] = s.rtree_height;
  d["metric_bytes"] = s.metricBytes();
  d["arena_live_bytes"] = s.arena_live_bytes;
  d["arena_high_water_bytes"] = s.arena_high_water;
  return d;
}

py::dict paramsDict(const gm::GmmapParams& p) {
  py::dict d;
  d["max_depth"] = p.max_depth;
  d["free_bases"] = gm::toString(p.free_bases);
  d["free_bases_rays"] = p.free_bases_rays;
  d["slope"] = gm::toString(p.slope);
  d["slope_lag_pixels"] = p.slope_lag_pixels;
  d["number_format"] = gm::toString(p.number_format);
  d["query_batch"] = p.query_batch;
  d["gau_bd_scale"] = p.gau_bd_scale;
  d["unexplored_evidence"] = p.unexplored_evidence;
  d["unexplored_variance"] = p.unexplored_variance;
  return d;
}

// (M, 3) or (3,) coordinates in, (occupancy, variance) float32 arrays of M (or scalars) out.
py::tuple query(GoldenMap& map, const py::array_t<float, py::array::c_style | py::array::forcecast>& pts) {
  const bool single = pts.ndim() == 1;
  if (!((single && pts.shape(0) == 3) || (pts.ndim() == 2 && pts.shape(1) == 3))) {
    throw py::value_error("query: points must be an array of shape (M, 3) or (3,)");
  }
  const py::ssize_t n = single ? 1 : pts.shape(0);
  std::vector<gm::Vec3> xs(static_cast<std::size_t>(n));
  const float* p = pts.data();
  for (py::ssize_t i = 0; i < n; ++i)
    xs[static_cast<std::size_t>(i)] = {p[3 * i], p[3 * i + 1], p[3 * i + 2]};
  // The GIL stays held: a query updates the map's counters, so two threads must not query one
  // map at once.
  const std::vector<gm::Occupancy> out = map.query(xs);
  if (single) return py::make_tuple(out[0].occupancy, out[0].variance);
  py::array_t<float> occ(n), var(n);
  auto o = occ.mutable_unchecked<1>();
  auto v = var.mutable_unchecked<1>();
  for (py::ssize_t i = 0; i < n; ++i) {
    o(i) = out[static_cast<std::size_t>(i)].occupancy;
    v(i) = out[static_cast<std::size_t>(i)].variance;
  }
  return py::make_tuple(occ, var);
}

}  // namespace

PYBIND11_MODULE(_golden, m) {
  m.doc() = "The golden GMMap model in-process (gleanmer_vp.golden is the public interface).";
  // The libraries log through spdlog's default logger: only warnings and worse reach Python's
  // stderr, in the CLI's one-line style.
  spdlog::set_level(spdlog::level::warn);
  spdlog::set_pattern("gleanmer_vp: %l: %v");

  static py::exception<gm::InputError> input_error(m, "InputError", PyExc_ValueError);
  static py::exception<gm::BufferFullError> full_error(m, "MapFullError", PyExc_RuntimeError);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const gm::InputError& e) {
      PyErr_SetString(input_error.ptr(), e.what());
    } catch (const gs::InputError& e) {
      PyErr_SetString(input_error.ptr(), e.what());
    } catch (const gm::MapFileError& e) {
      PyErr_SetString(input_error.ptr(), e.what());
    } catch (const gm::BufferFullError& e) {
      PyErr_SetString(full_error.ptr(), e.what());
    }
  });

  m.def("builtin_scenarios", &gs::builtinScenarioNames, "Names of the built-in scenarios.");

  py::class_<GoldenMap>(m, "GoldenMap")
      .def(py::init([](const std::string& scenario, const std::string& tum,
                       const std::string& tartanair, int frames, bool back_and_forth,
                       bool frame_cache, const std::string& free_bases, int free_bases_rays,
                       const std::string& slope, int slope_lag, const std::string& number_format,
                       int query_batch, std::uint32_t capacity_kb, bool skip_bad_frames) {
             GoldenOptions o;
             o.source.scenario = scenario;
             o.source.tum_dir = tum;
             o.source.tartanair_dir = tartanair;
             o.source.frames = frames;
             o.source.back_and_forth = back_and_forth;
             o.source.frame_cache = frame_cache;
             o.free_bases = free_bases;
             o.free_bases_rays = free_bases_rays;
             o.slope = slope;
             o.slope_lag = slope_lag;
             o.number_format = number_format;
             o.query_batch = query_batch;
             o.capacity_kb = capacity_kb;
             o.skip_bad_frames = skip_bad_frames;
             py::gil_scoped_release release;
             return new GoldenMap(o);
           }),
           py::arg("scenario"), py::arg("tum"), py::arg("tartanair"), py::arg("frames"),
           py::arg("back_and_forth"), py::arg("frame_cache"), py::arg("free_bases"),
           py::arg("free_bases_rays"), py::arg("slope"), py::arg("slope_lag"),
           py::arg("number_format"), py::arg("query_batch"), py::arg("capacity_kb"),
           py::arg("skip_bad_frames"))
      .def_property_readonly("source", &GoldenMap::source)
      .def_property_readonly("frames", &GoldenMap::framesDone)
      .def_property_readonly("frames_skipped", &GoldenMap::framesSkipped)
      .def_property_readonly("construction_seconds", &GoldenMap::constructionSeconds)
      .def_property_readonly("size", [](const GoldenMap& g) { return sizeDict(g.size()); })
      .def_property_readonly("params", [](const GoldenMap& g) { return paramsDict(g.params()); })
      .def_property_readonly("camera",
                             [](const GoldenMap& g) {
                               const gm::CameraIntrinsics& k = g.intrinsics();
                               py::dict d;
                               d["width"] = k.width;
                               d["height"] = k.height;
                               d["fx"] = k.fx;
                               d["fy"] = k.fy;
                               d["cx"] = k.cx;
                               d["cy"] = k.cy;
                               return d;
                             })
      .def("gaussians", &gaussianArrays)
      .def("query", &query, py::arg("points"));
}
