// OMPL 1.5's QRRT as the benchmark's peer: its levels' range reachable (MultiQuotient keeps the
// levels protected), and its planner data safe to take after any solve().
#pragma once

#include <limits>
#include <string>
#include <vector>

#include <ompl/base/PlannerData.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/geometric/planners/quotientspace/QRRT.h>

namespace humanoid_mldof {
namespace benchmark {

class QrrtPeer : public ompl::geometric::MultiQuotient<ompl::geometric::QRRTImpl> {
 public:
  /// range <= 0 leaves every level at OMPL's default (its setup() configures it per level).
  QrrtPeer(std::vector<ompl::base::SpaceInformationPtr>& levels, double range,
           const std::string& name = "ompl-qrrt");

  /// The full (last) level's range [m]; NaN without levels.
  double fullLevelRange() const;

  /// The levels whose graph is not empty, from the first.
  unsigned int grownLevels() const;

  /// OMPL 1.5.2's MultiQuotient::getPlannerData also takes the level after the last one solved,
  /// and QuotientSpaceGraph::getPlannerData reads that level's start vertex: when the time ran
  /// out before the level's first grow(), its graph is empty and the read crashes (`bench` on
  /// narrow_opening: about 1 QRRT run in 100, in ompl::tools::Benchmark's planner data).
  /// The same data, of the levels that have grown.
  void getPlannerData(ompl::base::PlannerData& data) const override;
};

}  // namespace benchmark
}  // namespace humanoid_mldof
