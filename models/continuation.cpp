#include "models/continuation.hpp"

#include <algorithm>
#include <cmath>

namespace gearopt {

std::string_view directionName(SweepDirection direction) { return direction == SweepDirection::Up ? "up" : "down"; }

double gearPairModeFrequency(const DriveTrain& drive) {
  for (const DriveMode& m : drive.modes) {
    if (m.kind == ModeKind::GearPair) return m.frequency;
  }
  return 0.0;
}

double rpmAtFrequencyRatio(const DriveTrain& drive, double ratio) {
  const double fn = gearPairModeFrequency(drive);
  if (!(fn > 0.0) || drive.pinionTeeth <= 0) throw ModelError("drive.model", "the drive train has no gear-pair mode");
  return ratio * fn * 60.0 / drive.pinionTeeth;
}

double frequencyRatioAt(const DriveTrain& drive, double rpm) {
  const double fn = gearPairModeFrequency(drive);
  if (!(fn > 0.0) || drive.pinionTeeth <= 0) throw ModelError("drive.model", "the drive train has no gear-pair mode");
  return drive.pinionTeeth * rpm / 60.0 / fn;
}

std::vector<DynamicResult> continuationSweep(const DriveTrain& drive, const DynamicMesh& mesh,
                                             const std::vector<double>& rpms, SweepDirection direction,
                                             const DynamicOptions& options,
                                             const std::function<void(int, int)>& progress,
                                             const std::atomic<bool>* stop) {
  std::vector<DynamicResult> results;
  results.reserve(rpms.size());
  const int total = static_cast<int>(rpms.size());
  // The previous speed's final state: its orbit (with the one-period Jacobian shooting can
  // update) when it had a one-period orbit, else where its integration ended.
  WarmStart previous;
  for (int i = 0; i < total; ++i) {
    if (stop && stop->load()) break;
    const std::size_t at = static_cast<std::size_t>(direction == SweepDirection::Up ? i : total - 1 - i);
    DynamicOptions o = options;
    if (i == 0) {
      o.continuation = false;  // the first speed starts as the caller says
    } else {
      o.continuation = true;
      o.warm = previous.valid ? &previous : nullptr;
    }
    DynamicResult r = solveDynamic(drive, mesh, rpms[at], o);
    if (r.next.valid && r.next.haveJacobian) {
      previous = r.next;
    } else {
      previous = r.end;  // invalid after a numerical failure: the next speed starts afresh
    }
    results.push_back(std::move(r));
    if (progress) progress(i + 1, total);
  }
  return results;
}

std::vector<HysteresisBand> findHysteresis(const std::vector<DynamicResult>& up, const std::vector<DynamicResult>& down,
                                           double relativeTolerance) {
  std::vector<const DynamicResult*> a, b;
  for (const DynamicResult& r : up) a.push_back(&r);
  for (const DynamicResult& r : down) b.push_back(&r);
  const auto bySpeed = [](const DynamicResult* x, const DynamicResult* y) { return x->rpm < y->rpm; };
  std::sort(a.begin(), a.end(), bySpeed);
  std::sort(b.begin(), b.end(), bySpeed);
  std::vector<HysteresisBand> bands;
  bool open = false;
  std::size_t j = 0;
  for (const DynamicResult* u : a) {
    while (j < b.size() && b[j]->rpm < u->rpm * (1.0 - 1e-12)) ++j;
    if (j >= b.size() || std::abs(b[j]->rpm - u->rpm) > 1e-12 * std::max(1.0, u->rpm)) continue;
    const DynamicResult* d = b[j];
    const std::string ru = responseName(u->response, u->orbitPeriods);
    const std::string rd = responseName(d->response, d->orbitPeriods);
    const double larger = std::max(u->dteRms, d->dteRms);
    const double difference = larger > 0.0 ? std::abs(u->dteRms - d->dteRms) / larger : 0.0;
    const bool differs = ru != rd || difference > relativeTolerance;
    if (!differs) {
      open = false;
      continue;
    }
    if (!open) {
      bands.emplace_back();
      bands.back().fromRpm = u->rpm;
      open = true;
    }
    HysteresisBand& band = bands.back();
    band.toRpm = u->rpm;
    band.rpm.push_back(u->rpm);
    band.upDteRms.push_back(u->dteRms);
    band.downDteRms.push_back(d->dteRms);
    band.upResponse.push_back(ru);
    band.downResponse.push_back(rd);
    if (difference >= band.largestDifference) {
      band.largestDifference = difference;
      band.largestDifferenceRpm = u->rpm;
    }
  }
  return bands;
}

}  // namespace gearopt
