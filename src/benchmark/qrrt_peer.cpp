#include "humanoid_mldof/benchmark/qrrt_peer.h"

#include <algorithm>

namespace og = ompl::geometric;

namespace humanoid_mldof {
namespace benchmark {

QrrtPeer::QrrtPeer(std::vector<ompl::base::SpaceInformationPtr>& levels, double range,
                   const std::string& name)
    : og::MultiQuotient<og::QRRTImpl>(levels, name) {
  if (range > 0)
    for (auto* q : quotientSpaces_) static_cast<og::QRRTImpl*>(q)->setRange(range);
}

double QrrtPeer::fullLevelRange() const {
  return quotientSpaces_.empty()
             ? std::numeric_limits<double>::quiet_NaN()
             : static_cast<const og::QRRTImpl*>(quotientSpaces_.back())->getRange();
}

unsigned int QrrtPeer::grownLevels() const {
  unsigned int k = 0;
  while (k < quotientSpaces_.size() &&
         static_cast<const og::QRRTImpl*>(quotientSpaces_[k])->getNumberOfVertices() > 0)
    ++k;
  return k;
}

void QrrtPeer::getPlannerData(ompl::base::PlannerData& data) const {
  // OMPL's own code, with its level limit lowered to the grown levels for the call.
  auto* self = const_cast<QrrtPeer*>(this);
  const unsigned int stop = stopAtLevel_;
  self->stopAtLevel_ = std::min(stop, grownLevels());
  try {
    og::MultiQuotient<og::QRRTImpl>::getPlannerData(data);
  } catch (...) {
    self->stopAtLevel_ = stop;
    throw;
  }
  self->stopAtLevel_ = stop;
}

}  // namespace benchmark
}  // namespace humanoid_mldof
