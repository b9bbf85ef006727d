#include "wingrock/fullorder/overset_assembly.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numeric>

#include <Eigen/Dense>
#include <nanoflann.hpp>

#include "centroid_tree.hpp"
#include "overset_geometry.hpp"

namespace wingrock::fullorder {

namespace {

using overset::add;
using overset::dot;
using overset::sub;

std::string where(const Vec3& x) {
  char buffer[96];
  std::snprintf(buffer, sizeof buffer, "(%.6g, %.6g, %.6g)", x[0], x[1], x[2]);
  return buffer;
}

// kd-trees over the reference centroids of one component (local cell indices).
using ComponentCentroids = detail::CentroidView;
using Tree = detail::CentroidTree;

Vec3 inverse_apply(const RigidTransform& t, const Vec3& x) {
  // R^T (x - t), without forming the inverse for every point.
  const Eigen::Vector3d d(x[0] - t.translation[0], x[1] - t.translation[1], x[2] - t.translation[2]);
  const Eigen::Vector3d r = t.rotation.transpose() * d;
  return {r[0], r[1], r[2]};
}

bool physical(const FlowVector& u) {
  if (!(u[0] > 0.0) || !std::isfinite(u[0])) return false;
  const double kinetic = 0.5 * (u[1] * u[1] + u[2] * u[2] + u[3] * u[3]) / u[0];
  return u[4] - kinetic > 0.0 && std::isfinite(u[4]);
}

}  // namespace

const char* to_string(CellRole role) {
  switch (role) {
    case CellRole::field: return "field";
    case CellRole::receptor: return "receptor";
    case CellRole::hole: return "hole";
    case CellRole::orphan: return "orphan";
  }
  return "?";
}

std::vector<std::string> overset_interpolation_names() {
  return {"least_squares", "quadratic_least_squares", "donor_cell"};
}

std::string OversetOptions::validate() const {
  if (fringe_layers < 2)
    return "fringe_layers = " + std::to_string(fringe_layers) + ": must be >= 2 (the second-order stencil needs two layers)";
  const auto names = overset_interpolation_names();
  if (std::find(names.begin(), names.end(), interpolation) == names.end())
    return "interpolation = '" + interpolation + "': must be one of least_squares, quadratic_least_squares, donor_cell";
  if (!(min_donor_quality > 0.0 && min_donor_quality <= 1.0))
    return "min_donor_quality = " + std::to_string(min_donor_quality) + ": must be in (0, 1]";
  if (orphan_rule != "nearest_donor" && orphan_rule != "error")
    return "orphan_rule = '" + orphan_rule + "': must be nearest_donor or error";
  if (search_candidates < 1 || search_candidates > 64)
    return "search_candidates = " + std::to_string(search_candidates) + ": must be in [1, 64]";
  if (max_walk_steps < 0) return "max_walk_steps = " + std::to_string(max_walk_steps) + ": must be >= 0";
  for (const ResolutionScale& r : resolution_scales)
    if (!(r.scale > 0.0) || !std::isfinite(r.scale))
      return "resolution scale of component '" + r.component + "' = " + std::to_string(r.scale) + ": must be > 0";
  if (!(containment_tolerance >= 0.0))
    return "containment_tolerance = " + std::to_string(containment_tolerance) + ": must be >= 0";
  return {};
}

// Everything built once from the reference geometry (component frames): kd-trees, cell faces, cell
// sizes, wall surfaces, allowed donor pairs, forced receptors.
struct OversetAssembly::Search {
  std::size_t num_components = 0;
  std::vector<ComponentCentroids> centroids;  // per component, views into the reference centroids
  std::vector<std::unique_ptr<Tree>> trees;
  std::vector<std::array<Vec3, 2>> box;       // per component: reference bounding box of its nodes (padded)
  std::vector<double> cell_size;                     // cbrt(volume), m
  std::vector<double> resolution_scale;              // per component: volume factor of step 4
  std::vector<overset::WallSurface> walls;           // per component (empty when it has no wall)
  std::vector<std::uint8_t> allowed;                 // allowed[a * K + b]: b may donate to a
  std::vector<std::uint8_t> forced;                  // per cell: within fringe_layers of an overset patch

  // The cell of component b containing the reference point p, or -1.
  Index find_containing(const Mesh& ref, const MeshComponent& comp, std::size_t b, const Vec3& p, int candidates,
                        int max_walk, double tolerance) const {
    const auto& bx = box[b];
    for (int d = 0; d < 3; ++d)
      if (p[d] < bx[0][d] || p[d] > bx[1][d]) return -1;
    const std::size_t k = std::min<std::size_t>(static_cast<std::size_t>(candidates), centroids[b].points.size());
    std::array<std::size_t, 64> index{};
    std::array<double, 64> dist2{};
    const std::size_t kk = std::min<std::size_t>(k, index.size());
    const std::size_t found = trees[b]->knnSearch(p.data(), kk, index.data(), dist2.data());
    if (found == 0) return -1;
    for (std::size_t i = 0; i < found; ++i) {
      const Index cell = comp.first_cell + static_cast<Index>(index[i]);
      if (violation(ref, cell, p).first <= tolerance * cell_size[static_cast<std::size_t>(cell)]) return cell;
    }
    Index cell = comp.first_cell + static_cast<Index>(index[0]);
    for (int step = 0; step < max_walk; ++step) {
      const auto [worst, face] = violation(ref, cell, p);
      if (worst <= tolerance * cell_size[static_cast<std::size_t>(cell)]) return cell;
      const Index nb = ref.face_neighbour(face);
      if (nb < 0) return -1;  // left the component through a boundary face
      cell = ref.face_owner(face) == cell ? nb : ref.face_owner(face);
    }
    return -1;
  }

  // Largest signed distance of p outside the face planes of a cell, and that face.
  std::pair<double, Index> violation(const Mesh& ref, Index cell, const Vec3& p) const {
    double worst = -std::numeric_limits<double>::infinity();
    Index worst_face = -1;
    const auto areas = ref.face_area_vectors();
    const auto centres = ref.face_centroids();
    for (const Index f : ref.cell_faces(cell)) {
      const Vec3& s = areas[static_cast<std::size_t>(f)];
      const double sign = ref.face_owner(f) == cell ? 1.0 : -1.0;
      const double area = std::sqrt(dot(s, s));
      const double d = sign * dot(sub(p, centres[static_cast<std::size_t>(f)]), s) / area;
      if (d > worst) {
        worst = d;
        worst_face = f;
      }
    }
    return {worst, worst_face};
  }
};

OversetAssembly::OversetAssembly(const CompositeMesh& composite, std::vector<PatchBoundary> boundaries,
                                 OversetOptions options)
    : composite_(composite), boundaries_(std::move(boundaries)), options_(std::move(options)),
      search_(std::make_unique<Search>()) {
  if (const std::string problem = options_.validate(); !problem.empty())
    throw std::invalid_argument("overset options: " + problem);
  const Mesh& ref = composite_.reference_mesh();
  const auto& comps = composite_.components();
  const std::size_t nk = comps.size();
  const auto nc = static_cast<std::size_t>(ref.num_cells());
  Search& s = *search_;
  s.num_components = nk;

  // Conditions per patch (by name, as FlowResidual).
  std::vector<BoundaryKind> kind(ref.patches().size(), BoundaryKind::farfield);
  std::vector<bool> seen(ref.patches().size(), false);
  for (const auto& b : boundaries_) {
    std::size_t p = 0;
    try {
      p = ref.patch_index(b.patch);
    } catch (const MeshError& e) {
      throw std::invalid_argument(std::string("overset assembly: boundary condition for an unknown patch: ") + e.what());
    }
    kind[p] = b.kind;
    seen[p] = true;
  }
  for (std::size_t p = 0; p < seen.size(); ++p)
    if (!seen[p]) throw std::invalid_argument("overset assembly: patch '" + ref.patches()[p].name + "' has no boundary condition");

  // Donor rules.
  s.allowed.assign(nk * nk, 1);
  for (std::size_t a = 0; a < nk; ++a) s.allowed[a * nk + a] = 0;
  for (const auto& rule : options_.donor_rules) {
    std::size_t a = 0;
    try {
      a = composite_.component_index(rule.receptor_component);
    } catch (const MeshError& e) {
      throw std::invalid_argument(std::string("overset options: donor_rules receptor_component: ") + e.what());
    }
    for (std::size_t b = 0; b < nk; ++b) s.allowed[a * nk + b] = 0;
    for (const auto& name : rule.donor_components) {
      std::size_t b = 0;
      try {
        b = composite_.component_index(name);
      } catch (const MeshError& e) {
        throw std::invalid_argument("overset options: donor_rules of '" + rule.receptor_component + "': " + e.what());
      }
      if (b == a)
        throw std::invalid_argument("overset options: donor_rules: component '" + name + "' cannot donate to itself");
      s.allowed[a * nk + b] = 1;
    }
  }

  // Resolution scales per component (step 4).
  s.resolution_scale.assign(nk, 1.0);
  for (const ResolutionScale& r : options_.resolution_scales) {
    try {
      s.resolution_scale[composite_.component_index(r.component)] = r.scale;
    } catch (const MeshError& e) {
      throw std::invalid_argument(std::string("overset options: resolution scale: ") + e.what());
    }
  }

  // Cell sizes.
  s.cell_size.resize(nc);
  for (std::size_t c = 0; c < nc; ++c) s.cell_size[c] = std::cbrt(ref.cell_volumes()[c]);

  // Trees, boxes, walls per component.
  const auto centres = ref.cell_centroids();
  s.centroids.resize(nk);
  s.trees.resize(nk);
  s.box.resize(nk);
  s.walls.resize(nk);
  for (std::size_t k = 0; k < nk; ++k) {
    const auto& c = comps[k];
    s.centroids[k].points = centres.subspan(static_cast<std::size_t>(c.first_cell), static_cast<std::size_t>(c.num_cells));
    s.trees[k] = std::make_unique<Tree>(3, s.centroids[k], nanoflann::KDTreeSingleIndexAdaptorParams(10));
    s.trees[k]->buildIndex();
    Vec3 lo{std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity()};
    Vec3 hi{-lo[0], -lo[1], -lo[2]};
    for (Index n = c.first_node; n < c.first_node + c.num_nodes; ++n)
      for (int d = 0; d < 3; ++d) {
        lo[d] = std::min(lo[d], ref.nodes()[static_cast<std::size_t>(n)][d]);
        hi[d] = std::max(hi[d], ref.nodes()[static_cast<std::size_t>(n)][d]);
      }
    const double pad = 1e-9 * std::max({hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]});
    for (int d = 0; d < 3; ++d) {
      lo[d] -= pad;
      hi[d] += pad;
    }
    s.box[k] = {lo, hi};
    std::vector<Index> wall_faces;
    for (std::size_t p = c.first_patch; p < c.first_patch + c.num_patches; ++p)
      if (kind[p] == BoundaryKind::slip_wall || kind[p] == BoundaryKind::no_slip_wall) {
        const auto& patch = ref.patches()[p];
        for (Index f = patch.first_face; f < patch.first_face + patch.num_faces; ++f) wall_faces.push_back(f);
      }
    s.walls[k] = overset::WallSurface(ref, wall_faces);
  }

  // Forced receptors: fringe_layers face layers from the overset patches.
  s.forced.assign(nc, 0);
  std::vector<Index> front, next;
  for (std::size_t p = 0; p < kind.size(); ++p)
    if (kind[p] == BoundaryKind::overset) {
      const auto& patch = ref.patches()[p];
      for (Index f = patch.first_face; f < patch.first_face + patch.num_faces; ++f) {
        const Index c = ref.face_owner(f);
        if (!s.forced[static_cast<std::size_t>(c)]) {
          s.forced[static_cast<std::size_t>(c)] = 1;
          front.push_back(c);
        }
      }
    }
  for (int layer = 1; layer < options_.fringe_layers; ++layer) {
    next.clear();
    for (Index c : front)
      for (const Index f : ref.cell_faces(c)) {
        const Index nb = ref.face_neighbour(f) < 0 ? -1 : (ref.face_owner(f) == c ? ref.face_neighbour(f) : ref.face_owner(f));
        if (nb >= 0 && !s.forced[static_cast<std::size_t>(nb)]) {
          s.forced[static_cast<std::size_t>(nb)] = 1;
          next.push_back(nb);
        }
      }
    front.swap(next);
  }
}

OversetAssembly::~OversetAssembly() = default;

void OversetAssembly::assemble() {
  const auto t0 = std::chrono::steady_clock::now();
  const Search& s = *search_;
  const Mesh& ref = composite_.reference_mesh();
  const Mesh& mesh = composite_.mesh();
  const auto& comps = composite_.components();
  const auto& place = composite_.placements();
  const std::size_t nk = comps.size();
  const Index nc = mesh.num_cells();
  const auto ncs = static_cast<std::size_t>(nc);
  const auto centres = mesh.cell_centroids();
  const auto volumes = ref.cell_volumes();
  const auto cell_comp = composite_.cell_components();
  const double tol = options_.containment_tolerance;

  // 1-2. Containing cells in every allowed component, and wall holes.
  std::vector<Index> contain(ncs * nk, -1);
  std::vector<std::uint8_t> wall_hole(ncs, 0);
#pragma omp parallel for schedule(dynamic, 512)
  for (Index c = 0; c < nc; ++c) {
    const auto cs = static_cast<std::size_t>(c);
    const std::size_t a = cell_comp[cs];
    for (std::size_t b = 0; b < nk; ++b) {
      if (!s.allowed[a * nk + b]) continue;
      const Vec3 p = inverse_apply(place[b], centres[cs]);
      const Index d = s.find_containing(ref, comps[b], b, p, options_.search_candidates, options_.max_walk_steps, tol);
      contain[cs * nk + b] = d;
      if (d < 0 && options_.wall_hole_cutting && s.walls[b].inside(p)) wall_hole[cs] = 1;
    }
  }

  // 4. Implicit hole cutting: covered by a finer cell of another component that may be a field cell.
  std::vector<std::uint8_t> nonfield(ncs, 0);
  for (std::size_t c = 0; c < ncs; ++c) {
    if (s.forced[c] || wall_hole[c]) {
      nonfield[c] = 1;
      continue;
    }
    if (!options_.implicit_hole_cutting) continue;
    for (std::size_t b = 0; b < nk; ++b) {
      const Index d = contain[c * nk + b];
      if (d < 0) continue;
      const auto ds = static_cast<std::size_t>(d);
      if (!s.forced[ds] && !wall_hole[ds] &&
          volumes[ds] * s.resolution_scale[b] < volumes[c] * s.resolution_scale[cell_comp[c]]) {
        nonfield[c] = 1;
        break;
      }
    }
  }

  auto neighbour = [&](Index c, Index f) {
    const Index nb = ref.face_neighbour(f);
    return nb < 0 ? Index{-1} : (ref.face_owner(f) == c ? nb : ref.face_owner(f));
  };

  std::vector<CellRole> roles(ncs);
  std::vector<Index> donor(ncs, -1);  // the chosen containing donor cell per receptor
  statistics_ = {};
  const int max_rounds = 50;
  for (int round = 0;; ++round) {
    // 5. Fringe: non-field cells within fringe_layers of a field cell are receptors; forced ones always.
    for (std::size_t c = 0; c < ncs; ++c) roles[c] = nonfield[c] ? CellRole::hole : CellRole::field;
    std::vector<Index> front, next;
    for (Index c = 0; c < nc; ++c)
      if (roles[static_cast<std::size_t>(c)] == CellRole::field) front.push_back(c);
    for (int layer = 0; layer < options_.fringe_layers; ++layer) {
      next.clear();
      for (Index c : front)
        for (const Index f : ref.cell_faces(c)) {
          const Index nb = neighbour(c, f);
          if (nb < 0) continue;
          const auto nbs = static_cast<std::size_t>(nb);
          if (roles[nbs] == CellRole::hole && !wall_hole[nbs]) {
            roles[nbs] = CellRole::receptor;
            next.push_back(nb);
          }
        }
      front.swap(next);
    }
    for (std::size_t c = 0; c < ncs; ++c)
      if (s.forced[c] && !wall_hole[c]) roles[c] = CellRole::receptor;

    // Donors: the smallest containing cell that is a valid donor.
    auto valid = [&](Index d) {
      const CellRole r = roles[static_cast<std::size_t>(d)];
      return r == CellRole::field || (options_.allow_receptor_donors && r == CellRole::receptor);
    };
    std::vector<Index> revive;
    for (std::size_t c = 0; c < ncs; ++c) {
      donor[c] = -1;
      if (roles[c] != CellRole::receptor) continue;
      double best = std::numeric_limits<double>::infinity();
      Index fallback = -1;
      for (std::size_t b = 0; b < nk; ++b) {
        const Index d = contain[c * nk + b];
        if (d < 0) continue;
        const auto ds = static_cast<std::size_t>(d);
        if (valid(d)) {
          if (volumes[ds] < best) {
            best = volumes[ds];
            donor[c] = d;
          }
        } else if (!s.forced[ds] && !wall_hole[ds] && nonfield[ds]) {
          fallback = d;  // a covered cell: make it a field cell again
        }
      }
      if (donor[c] < 0 && fallback >= 0) revive.push_back(fallback);
    }
    if (revive.empty() || round == max_rounds) break;
    for (Index d : revive) {
      if (nonfield[static_cast<std::size_t>(d)]) ++statistics_.uncovered_cells;
      nonfield[static_cast<std::size_t>(d)] = 0;
    }
  }

  // 6-7. Stencils and orphans.
  const bool quadratic = options_.interpolation == "quadratic_least_squares";
  const bool least_squares = options_.interpolation == "least_squares" || quadratic;
  // Donor quality: 1 / sum |w| (1 for a convex combination), 0 for no stencil.
  auto quality_of = [](const std::vector<double>& weights) {
    double sum_abs = 0.0;
    for (double v : weights) sum_abs += std::abs(v);
    return weights.empty() ? 0.0 : 1.0 / sum_abs;
  };
  DonorStencils st;
  auto valid = [&](Index d) {
    const CellRole r = roles[static_cast<std::size_t>(d)];
    return r == CellRole::field || (options_.allow_receptor_donors && r == CellRole::receptor);
  };
  std::vector<Index> points;
  for (Index c = 0; c < nc; ++c) {
    const auto cs = static_cast<std::size_t>(c);
    if (roles[cs] != CellRole::receptor) continue;
    Index d = donor[cs];
    bool orphan = false;
    if (d < 0) {
      bool inside_any = false;
      for (std::size_t b = 0; b < nk; ++b) inside_any = inside_any || contain[cs * nk + b] >= 0;
      const std::string& name = comps[cell_comp[cs]].name;
      if (!inside_any && s.forced[cs])
        throw OversetError("overset assembly: a component lies (partly) outside the background: component '" + name +
                           "' cell " + std::to_string(c - comps[cell_comp[cs]].first_cell) + " (composite cell " +
                           std::to_string(c) + ") at " + where(centres[cs]) +
                           " has no donor and is not inside any other component");
      if (options_.orphan_rule == "error")
        throw OversetError("overset assembly: orphan receptor: component '" + name + "' cell " +
                           std::to_string(c - comps[cell_comp[cs]].first_cell) + " at " + where(centres[cs]) +
                           " has no valid donor (orphan_rule = error)");
      // Nearest valid donor by centre distance over the allowed components.
      double best = std::numeric_limits<double>::infinity();
      const std::size_t a = cell_comp[cs];
      for (std::size_t b = 0; b < nk; ++b) {
        if (!s.allowed[a * nk + b]) continue;
        const Vec3 p = inverse_apply(place[b], centres[cs]);
        for (std::size_t k : {std::size_t{32}, std::size_t{1024}}) {
          const std::size_t kk = std::min<std::size_t>(k, s.centroids[b].points.size());
          std::vector<std::size_t> index(kk);
          std::vector<double> dist2(kk);
          const std::size_t found = s.trees[b]->knnSearch(p.data(), kk, index.data(), dist2.data());
          bool hit = false;
          for (std::size_t i = 0; i < found; ++i) {
            const Index cand = comps[b].first_cell + static_cast<Index>(index[i]);
            if (valid(cand)) {
              if (dist2[i] < best) {
                best = dist2[i];
                d = cand;
              }
              hit = true;
              break;
            }
          }
          if (hit) break;
        }
      }
      if (d < 0)
        throw OversetError("overset assembly: component '" + name + "' cell " +
                           std::to_string(c - comps[cell_comp[cs]].first_cell) + " at " + where(centres[cs]) +
                           " has no donor: no other component has a field cell");
      orphan = true;
      roles[cs] = CellRole::orphan;
      statistics_.orphans.push_back({c, name, centres[cs]});
    }
    const std::size_t b = cell_comp[static_cast<std::size_t>(d)];
    const Vec3 p = inverse_apply(place[b], centres[cs]);  // receptor centre in the donor's frame
    points.assign(1, d);
    if (least_squares && !orphan) {
      for (const Index f : ref.cell_faces(d)) {
        const Index nb = neighbour(d, f);
        if (nb >= 0 && valid(nb)) points.push_back(nb);
      }
      if (quadratic) {  // and their face neighbours: >= 10 points for the quadratic fit
        const std::size_t ring = points.size();
        for (std::size_t i = 1; i < ring; ++i)
          for (const Index f : ref.cell_faces(points[i])) {
            const Index nb = neighbour(points[i], f);
            if (nb >= 0 && valid(nb) && std::find(points.begin(), points.end(), nb) == points.end()) points.push_back(nb);
          }
      }
    }
    std::vector<double> w;
    if (quadratic && !orphan) w = overset::quadratic_least_squares_weights(ref.cell_centroids(), points, p);
    const bool quadratic_used = !w.empty() && quality_of(w) >= options_.min_donor_quality;
    if (quadratic_used) ++statistics_.quadratic_stencils;
    else w = overset::linear_least_squares_weights(ref.cell_centroids(), points, p);  // linear, or the quadratic's fallback
    double quality = quality_of(w);
    if (w.empty() || quality < options_.min_donor_quality) {
      if (!w.empty() || points.size() > 1) ++statistics_.low_quality_stencils;
      points.assign(1, d);
      w.assign(1, 1.0);
      quality = 1.0;
    }
    st.receptors.push_back(c);
    st.donor_cells.insert(st.donor_cells.end(), points.begin(), points.end());
    st.weights.insert(st.weights.end(), w.begin(), w.end());
    st.offsets.push_back(static_cast<Index>(st.donor_cells.size()));
    st.donor_component.push_back(b);
    st.quality.push_back(quality);
    statistics_.min_donor_quality = std::min(statistics_.min_donor_quality, quality);
  }

  // Revived cells: holes of the previous assembly that are solved for or interpolated now.
  revived_.clear();
  revived_stencils_ = {};
  if (roles_.size() == ncs)
    for (std::size_t c = 0; c < ncs; ++c) {
      if (roles_[c] != CellRole::hole || roles[c] == CellRole::hole) continue;
      revived_.push_back(static_cast<Index>(c));
      Index d = -1;
      for (std::size_t b = 0; b < nk && d < 0; ++b) {
        const Index cand = contain[c * nk + b];
        if (cand >= 0 && roles[static_cast<std::size_t>(cand)] == CellRole::field) d = cand;
      }
      if (d < 0) continue;
      revived_stencils_.receptors.push_back(static_cast<Index>(c));
      revived_stencils_.donor_cells.push_back(d);
      revived_stencils_.weights.push_back(1.0);
      revived_stencils_.offsets.push_back(static_cast<Index>(revived_stencils_.donor_cells.size()));
      revived_stencils_.donor_component.push_back(cell_comp[static_cast<std::size_t>(d)]);
      revived_stencils_.quality.push_back(1.0);
    }

  // Fringe defects: holes (inside walls) next to field cells within fringe_layers.
  for (std::size_t c = 0; c < ncs; ++c) {
    switch (roles[c]) {
      case CellRole::field: ++statistics_.field_cells; break;
      case CellRole::receptor: ++statistics_.receptor_cells; break;
      case CellRole::hole: ++statistics_.hole_cells; break;
      case CellRole::orphan: ++statistics_.orphan_cells; break;
    }
    if (roles[c] != CellRole::field) continue;
    for (const Index f : ref.cell_faces(static_cast<Index>(c))) {
      const Index nb = neighbour(static_cast<Index>(c), f);
      if (nb >= 0 && roles[static_cast<std::size_t>(nb)] == CellRole::hole) {
        ++statistics_.fringe_defects;
        break;
      }
    }
  }
  roles_ = std::move(roles);
  stencils_ = std::move(st);
  statistics_.assembly_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

void OversetAssembly::interpolate(std::span<FlowVector> u) const {
  if (u.size() != roles_.size())
    throw std::invalid_argument("overset interpolate: " + std::to_string(u.size()) + " states for " +
                                std::to_string(roles_.size()) + " cells");
  const DonorStencils& st = stencils_;
  const auto nr = static_cast<std::ptrdiff_t>(st.receptors.size());
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t k = 0; k < nr; ++k) {
    FlowVector value{};
    for (Index j = st.offsets[static_cast<std::size_t>(k)]; j < st.offsets[static_cast<std::size_t>(k) + 1]; ++j) {
      const FlowVector& ud = u[static_cast<std::size_t>(st.donor_cells[static_cast<std::size_t>(j)])];
      const double w = st.weights[static_cast<std::size_t>(j)];
      for (int v = 0; v < kFlowVariables; ++v) value[v] += w * ud[v];
    }
    if (!physical(value)) value = u[static_cast<std::size_t>(st.donor_cells[static_cast<std::size_t>(st.offsets[static_cast<std::size_t>(k)])])];
    u[static_cast<std::size_t>(st.receptors[static_cast<std::size_t>(k)])] = value;
  }
}

void OversetAssembly::interpolate(std::span<double> values, std::size_t stride) const {
  if (stride == 0 || values.size() != stride * roles_.size())
    throw std::invalid_argument("overset interpolate: " + std::to_string(values.size()) + " values with stride " +
                                std::to_string(stride) + " for " + std::to_string(roles_.size()) + " cells");
  const DonorStencils& st = stencils_;
  const auto nr = static_cast<std::ptrdiff_t>(st.receptors.size());
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t k = 0; k < nr; ++k) {
    const auto r = static_cast<std::size_t>(st.receptors[static_cast<std::size_t>(k)]);
    for (std::size_t v = 0; v < stride; ++v) {
      double value = 0.0;
      for (Index j = st.offsets[static_cast<std::size_t>(k)]; j < st.offsets[static_cast<std::size_t>(k) + 1]; ++j)
        value += st.weights[static_cast<std::size_t>(j)] *
                 values[static_cast<std::size_t>(st.donor_cells[static_cast<std::size_t>(j)]) * stride + v];
      values[r * stride + v] = value;
    }
  }
}

void OversetAssembly::initialise_revived(std::span<FlowVector> u) const {
  if (u.size() != roles_.size())
    throw std::invalid_argument("overset initialise_revived: " + std::to_string(u.size()) + " states for " +
                                std::to_string(roles_.size()) + " cells");
  const DonorStencils& st = revived_stencils_;
  for (std::size_t k = 0; k < st.receptors.size(); ++k)
    u[static_cast<std::size_t>(st.receptors[k])] = u[static_cast<std::size_t>(st.donor_cells[static_cast<std::size_t>(st.offsets[k])])];
}

CellConstraint OversetAssembly::constraint() const {
  CellConstraint c;
  c.fixed.resize(roles_.size());
  for (std::size_t i = 0; i < roles_.size(); ++i) c.fixed[i] = roles_[i] == CellRole::field ? 0 : 1;
  c.apply = [this](std::span<FlowVector> u, std::span<double> turbulence) {
    interpolate(u);
    if (!turbulence.empty()) interpolate(turbulence, turbulence.size() / roles_.size());
  };
  // The linear map of interpolate() (receptors and orphans; holes stay frozen) for implicit coupling.
  c.rows = stencils_.receptors;
  c.offsets = stencils_.offsets;
  c.cells = stencils_.donor_cells;
  c.weights = stencils_.weights;
  return c;
}

std::vector<CellField> OversetAssembly::debug_fields() const {
  const std::size_t n = roles_.size();
  CellField role{"OversetRole", std::vector<double>(n)}, comp{"OversetComponent", std::vector<double>(n)},
      dcomp{"OversetDonorComponent", std::vector<double>(n, -1.0)}, dcell{"OversetDonorCell", std::vector<double>(n, -1.0)},
      quality{"OversetDonorQuality", std::vector<double>(n, 1.0)};
  const auto cell_comp = composite_.cell_components();
  for (std::size_t c = 0; c < n; ++c) {
    role.values[c] = static_cast<double>(static_cast<int>(roles_[c]));
    comp.values[c] = static_cast<double>(cell_comp[c]);
  }
  const DonorStencils& st = stencils_;
  for (std::size_t k = 0; k < st.receptors.size(); ++k) {
    const auto r = static_cast<std::size_t>(st.receptors[k]);
    dcomp.values[r] = static_cast<double>(st.donor_component[k]);
    dcell.values[r] = static_cast<double>(st.donor_cells[static_cast<std::size_t>(st.offsets[k])]);
    quality.values[r] = st.quality[k];
  }
  return {role, comp, dcomp, dcell, quality};
}

ConservationError overset_conservation_error(const FlowResidual& residual, std::span<const FlowVector> cell_residuals,
                                             std::span<const CellRole> roles, double reference_area) {
  const Mesh& mesh = residual.mesh();
  if (cell_residuals.size() != static_cast<std::size_t>(mesh.num_cells()) || roles.size() != cell_residuals.size())
    throw std::invalid_argument("overset_conservation_error: residuals and roles need one entry per cell");
  if (!(reference_area > 0.0)) throw std::invalid_argument("overset_conservation_error: reference_area must be > 0");
  FlowVector sum{};
  for (std::size_t c = 0; c < cell_residuals.size(); ++c)
    if (roles[c] == CellRole::field)
      for (int v = 0; v < kFlowVariables; ++v) sum[v] += cell_residuals[c][v];
  const auto fluxes = residual.face_fluxes();
  for (Index f = mesh.num_interior_faces(); f < mesh.num_faces(); ++f) {
    if (roles[static_cast<std::size_t>(mesh.face_owner(f))] != CellRole::field) continue;
    if (residual.boundary_of_face(f).kind == BoundaryKind::overset) continue;
    for (int v = 0; v < kFlowVariables; ++v) sum[v] -= fluxes[static_cast<std::size_t>(f)][v];
  }
  // Scales from the free stream (primitive).
  const FlowVector& q = residual.free_stream();
  const double rho = q[0];
  const double speed = std::sqrt(q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
  const double gamma = residual.gas().gamma;
  const double enthalpy = gamma / (gamma - 1.0) * q[4] / rho + 0.5 * speed * speed;
  const double mass = rho * speed * reference_area;
  ConservationError e;
  e.relative[0] = sum[0] / mass;
  for (int v = 1; v < 4; ++v) e.relative[v] = sum[v] / (mass * speed);
  e.relative[4] = sum[4] / (mass * enthalpy);
  return e;
}

}  // namespace wingrock::fullorder
