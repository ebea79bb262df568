#include "models/helical_static.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <stdexcept>

#include "models/lead_modification.hpp"

namespace gearopt {

int faceSliceCount(const GearSystem& system) {
  return system.face.slices > 0 ? system.face.slices : kDefaultFaceSlices;
}

HelicalFace buildHelicalFace(const GearSystem& system, int slices) {
  if (slices < 1) throw std::invalid_argument("buildHelicalFace: at least one slice");
  HelicalFace face;
  const HelicalMesh h = buildHelicalGeometry(system);
  face.helix = h.helix;
  face.transverse = h.transverse;
  face.layout = faceSlices(system, face.helix, slices);
  face.sliceModel = faceSliceSystem(system, slices);
  const double rb1 = face.transverse.pinion.baseRadius;
  SliceTableCache cache;
  // The tooth compliance of the normal section, sampled once per face; each distinct slice table
  // takes it once.
  const NormalSectionCompliance normal = normalSectionCompliance(system, face.helix, face.sliceModel.faceWidth);
  std::map<const MeshTables*, std::shared_ptr<const MeshTables>> normalTables;
  std::vector<std::shared_ptr<const MeshTables>> tables;
  // The load check is made once, on the tables the slices use (with the normal section's
  // compliance, the mapped ones), at the face's torque (below), not by each slice as built.
  GearSystem built = face.sliceModel;
  built.allowImplausible = true;
  for (const FaceSlice& slice : face.layout) {
    face.rollOffset.push_back(slice.stagger / rb1);
    std::shared_ptr<const MeshTables> t = cache.tables(built, face.rollOffset.back());
    if (normal.active) {
      std::shared_ptr<const MeshTables>& mapped = normalTables[t.get()];
      if (!mapped) {
        auto copy = std::make_shared<MeshTables>(*t);
        applyNormalSectionCompliance(normal, *copy);
        mapped = std::move(copy);
      }
      t = mapped;
    }
    tables.push_back(std::move(t));
  }
  // The pitch-point deflection does not depend on the slice's stagger (a position on the line of
  // action, not a table sample): one slice's check at its share of the torque is every slice's.
  if (!system.allowImplausible) {
    checkLoadPlausible(*tables.front(), system.torque, "operating.torque", face.sliceModel.torque / system.torque);
  }
  face.mesh = buildSlicedMesh(std::move(tables), rb1);
  const MeshGeometry& g = face.mesh.slices.front()->geometry;
  const int M = face.sliceModel.meshPositions;
  for (int k = 0; k < M; ++k) face.rollAngle.push_back((g.sStart + g.basePitch * k / M) / rb1);
  return face;
}

namespace {

// The samples of one flank of `t` (0 pinion, 1 gear): its contacts on the line of action, roll
// increasing, each value times `scale`. (An extension contact is not one: the mate's tip corner,
// off the line of action, lies a gap away from the flank, its compliance a few per cent from the
// flank's at that roll.)
NormalSectionTooth flankSamples(const MeshTables& t, int i, double scale) {
  const ToothGeometry& tooth = i == 0 ? t.geometry.pinion : t.geometry.gear;
  NormalSectionTooth out;
  out.referenceRadius = 0.5 * tooth.teeth * tooth.module;
  out.baseRadius = tooth.baseRadius;
  std::vector<std::array<double, 4>> samples;
  for (std::size_t idx = 0; idx < t.zone.size(); ++idx) {
    if (t.zone[idx] != PairZone::Theoretical) continue;
    const WeberTerm& w = i == 0 ? t.weber[idx].pinion : t.weber[idx].gear;
    samples.push_back({i == 0 ? t.pinionRoll[idx] : t.gearRoll[idx],
                       i == 0 ? t.pinionCompliance[idx] : t.gearCompliance[idx], w.a, w.b});
  }
  std::sort(samples.begin(), samples.end());
  for (const std::array<double, 4>& x : samples) {
    if (!out.roll.empty() && !(x[0] > out.roll.back())) continue;  // one sample per roll
    out.roll.push_back(x[0]);
    out.structural.push_back(x[1] * scale);
    out.weberA.push_back(x[2] * scale);
    out.weberB.push_back(x[3] * scale);
  }
  if (out.roll.empty()) throw std::logic_error("normalSectionCompliance: no contact on a flank");
  return out;
}

GearSystem sampledSection(const GearSystem& section, double width) {
  GearSystem v = sliceSystem(section, width);
  v.face = FaceSpec{};
  // The load check is the slices' own, on their mapped tables (buildHelicalFace).
  v.allowImplausible = true;
  v.meshPositions = kNormalSectionPositions;
  return v;
}

}  // namespace

NormalSectionCompliance normalSectionCompliance(const GearSystem& system, const HelicalGeometry& helix, double width) {
  NormalSectionCompliance n;
  if (system.face.helix.angle == 0.0) return n;
  n.active = true;
  n.baseHelixAngle = helix.baseHelixAngle;
  const GearSystem v = sampledSection(normalSection(system), width);
  const MeshTables normal = buildMeshTables(v, buildGeometry(v));
  const GearSystem t = sampledSection(transverseSection(system), width);
  const MeshTables transverse = buildMeshTables(t, buildGeometry(t));
  const double projection = 1.0 / std::cos(helix.baseHelixAngle);
  for (int i = 0; i < 2; ++i) {
    n.tooth[i] = flankSamples(normal, i, projection);
    // The tip ratios: the transverse flank's last sample is its tip (on the line of action).
    const NormalSectionTooth flank = flankSamples(transverse, i, 1.0);
    const ToothGeometry& tooth = i == 0 ? transverse.geometry.pinion : transverse.geometry.gear;
    const FlankCompliance::Value tip = n.tooth[i].atHeight(heightOverReference(tooth, flank.roll.back()));
    n.tooth[i].tipStructural = tip.structural / flank.structural.back();
    n.tooth[i].tipWeberA = tip.a / flank.weberA.back();
    n.tooth[i].tipWeberB = tip.b / flank.weberB.back();
  }
  n.flanks = std::make_shared<const std::array<FlankCompliance, 2>>(
      std::array<FlankCompliance, 2>{n.tooth[0], n.tooth[1]});
  return n;
}

void applyNormalSectionCompliance(const NormalSectionCompliance& n, MeshTables& t) {
  if (!n.active) return;
  const ToothGeometry* teeth[2] = {&t.geometry.pinion, &t.geometry.gear};
  // The table's own flanks on the line of action, as built (transverse), for the extension ratios.
  const NormalSectionTooth transverse[2] = {flankSamples(t, 0, 1.0), flankSamples(t, 1, 1.0)};
  for (std::size_t idx = 0; idx < t.zone.size(); ++idx) {
    const PairZone zone = t.zone[idx];
    if (zone == PairZone::Unavailable) continue;
    for (int i = 0; i < 2; ++i) {
      const NormalSectionTooth& v = n.tooth[i];
      double& structural = i == 0 ? t.pinionCompliance[idx] : t.gearCompliance[idx];
      WeberTerm& w = i == 0 ? t.weber[idx].pinion : t.weber[idx].gear;
      // The tip corner of this tooth: the gear's in the approach extension, the pinion's in the recess.
      if (zone == (i == 0 ? PairZone::Recess : PairZone::Approach)) {
        structural *= v.tipStructural;
        w.a *= v.tipWeberA;
        w.b *= v.tipWeberB;
        continue;
      }
      // The virtual flank at the same height over the reference circle (heights are equal in the
      // normal and transverse sections).
      const double height = heightOverReference(*teeth[i], i == 0 ? t.pinionRoll[idx] : t.gearRoll[idx]);
      const FlankCompliance::Value x = v.atHeight(height);
      if (zone == PairZone::Theoretical) {
        structural = x.structural;
        w.a = x.a;
        w.b = x.b;
        continue;
      }
      // The mate's tip corner against this flank, off the line of action: its own value times the
      // normal over the transverse flank's at that height.
      const FlankCompliance::Value own = transverse[i].atHeight(height);
      structural *= x.structural / own.structural;
      w.a *= x.a / own.a;
      w.b *= x.b / own.b;
    }
  }
  t.flankCompliance = n.flanks;
  packMeshTables(t);
}

namespace {

void pointDesigns(HelicalFaceDesign& d) {
  const bool shared = d.profiles.size() == 1;
  for (std::size_t j = 0; j < d.designs.size(); ++j) d.designs[j].profile = &d.profiles[shared ? 0 : j];
}

}  // namespace

HelicalFaceDesign::HelicalFaceDesign(const HelicalFaceDesign& other)
    : profiles(other.profiles), designs(other.designs) {
  pointDesigns(*this);
}

HelicalFaceDesign& HelicalFaceDesign::operator=(const HelicalFaceDesign& other) {
  if (this == &other) return *this;
  profiles = other.profiles;
  designs = other.designs;
  pointDesigns(*this);
  return *this;
}

Modification resolveModelProfile(const HelicalFace& face, double torque) {
  // The slice model keeps the model's profile specs (transverseSection): their percent starts
  // refer to the transverse profile every slice shares.
  const int N = static_cast<int>(face.layout.size());
  return resolveModification(face.sliceModel, *face.mesh.slices.front(), torque / N);
}

HelicalFaceDesign helicalFaceDesign(const GearSystem& system, const HelicalFace& face, const Modification& profile) {
  HelicalFaceDesign d;
  const FaceSpec& f = system.face;
  const bool measured = !f.topography[0].empty() || !f.topography[1].empty();
  const std::size_t N = face.layout.size();
  if (!measured) {
    d.profiles.push_back(profile);
  } else {
    // A measured topography is the flank's whole deviation: that gear's deviation on slice j is
    // the grid's row at y_j, as a digitised profile of the slice.
    for (const FaceSlice& slice : face.layout) {
      Modification m = profile;
      for (std::size_t g = 0; g < 2; ++g) {
        if (!f.topography[g].empty()) m.gear[g] = topographyProfile(f.topography[g], slice.y);
      }
      d.profiles.push_back(std::move(m));
    }
  }
  d.designs.resize(N);
  for (std::size_t j = 0; j < N; ++j) {
    // The misalignment is the mesh's, not a flank's; the solve adds the two entries, so it rides
    // with the pinion's lead.
    const FaceSeparation sep = faceSeparation(f, system.faceWidth, face.layout[j].y);
    d.designs[j].lead = {sep.pinion + sep.mesh, sep.gear};
  }
  pointDesigns(d);
  return d;
}

FaceLoadFactor faceLoadFactor(const HelicalFace& face, const double* cycleLineLoad) {
  const std::size_t N = face.layout.size();
  double sum = 0.0, width = 0.0;
  for (std::size_t j = 0; j < N; ++j) {
    sum += cycleLineLoad[j] * face.layout[j].width;
    width += face.layout[j].width;
  }
  const double mean = sum / width;
  FaceLoadFactor result;
  // The cycle's line load over the face: linear between the slice centres and extended linearly
  // to the face ends (never below zero), half a slice beyond the outermost centres, where ISO
  // 6336-1's linear distribution peaks. Its largest value is at a centre or an end.
  auto consider = [&result, mean](double w, double y) {
    const double factor = std::max(w, 0.0) / mean;
    if (factor > result.factor) {
      result.factor = factor;
      result.position = y;
    }
  };
  for (std::size_t j = 0; j < N; ++j) consider(cycleLineLoad[j], face.layout[j].y);
  if (N >= 2) {
    const double half = 0.5 * face.helix.faceWidth;
    auto end = [&](std::size_t a, std::size_t b, double yEnd) {
      const double ya = face.layout[a].y, yb = face.layout[b].y;
      consider(cycleLineLoad[a] + (cycleLineLoad[a] - cycleLineLoad[b]) * (yEnd - ya) / (ya - yb), yEnd);
    };
    end(0, 1, -half);
    end(N - 1, N - 2, half);
  }
  return result;
}

HelicalStaticResult solveHelicalStatic(const HelicalFace& face, const HelicalFaceDesign& design, double torque) {
  FaceScratch scratch;
  HelicalStaticResult r;
  solveHelicalStatic(face, design, torque, scratch, r);
  return r;
}

void solveHelicalStatic(const HelicalFace& face, const HelicalFaceDesign& design, double torque, FaceScratch& scratch,
                        HelicalStaticResult& r) {
  solveSlicedStatic(face.mesh, design.designs, torque, scratch.solve, r.sliced);
  r.rollAngle.assign(face.rollAngle.begin(), face.rollAngle.end());
  const std::size_t N = face.layout.size();
  const auto M = static_cast<std::size_t>(r.sliced.positions);
  // Every accumulated value from zero, the arrays' storage reused.
  r.facePosition.clear();
  r.cycleLineLoad.clear();
  r.peakLineLoad = 0.0;
  r.peakLineLoadPosition = 0.0;
  r.peakLineLoadRoll = 0.0;
  r.instantaneousLoadFactor = 0.0;
  double sum = 0.0, width = 0.0;
  for (std::size_t j = 0; j < N; ++j) {
    const SliceStaticResult& x = r.sliced.slices[j];
    r.facePosition.push_back(face.layout[j].y);
    double mean = 0.0;
    for (std::size_t k = 0; k < M; ++k) {
      mean += x.lineLoad[k];
      if (x.lineLoad[k] > r.peakLineLoad) {
        r.peakLineLoad = x.lineLoad[k];
        r.peakLineLoadPosition = face.layout[j].y;
        r.peakLineLoadRoll = face.rollAngle[k];
      }
    }
    mean /= static_cast<double>(M);
    r.cycleLineLoad.push_back(mean);
    sum += mean * x.faceWidth;
    width += x.faceWidth;
  }
  r.meanLineLoad = sum / width;
  const FaceLoadFactor f = faceLoadFactor(face, r.cycleLineLoad.data());
  r.faceLoadFactor = f.factor;
  r.faceLoadFactorPosition = f.position;
  for (std::size_t k = 0; k < M; ++k) {
    double peak = 0.0, load = 0.0;
    for (std::size_t j = 0; j < N; ++j) {
      const SliceStaticResult& x = r.sliced.slices[j];
      peak = std::max(peak, x.lineLoad[k]);
      load += x.lineLoad[k] * x.faceWidth;
    }
    if (load > 0.0) r.instantaneousLoadFactor = std::max(r.instantaneousLoadFactor, peak * width / load);
  }
}

FaceLoadFactor helicalFaceLoadFactor(const HelicalFace& face, const HelicalFaceDesign& design, double torque,
                                     FaceScratch& scratch, bool* converged) {
  scratch.lineLoad.resize(face.layout.size());  // allocates on first use only
  slicedCycleLineLoads(face.mesh, design.designs, torque, scratch.solve, scratch.lineLoad.data(), converged);
  return faceLoadFactor(face, scratch.lineLoad.data());
}

double helicalTransmissionErrorPtp(const HelicalFace& face, const HelicalFaceDesign& design, double torque,
                                   StaticScratch& scratch, bool* converged) {
  return slicedTransmissionErrorPtp(face.mesh, design.designs, torque, scratch, converged);
}

}  // namespace gearopt
