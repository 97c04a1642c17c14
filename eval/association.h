#pragma once
// Stamp association for the metrics. The implementation moved to slam/core/stamp_association.h
// so that datasets/ can pair rgb and depth stamps without depending on eval/; these names keep
// every eval caller (and its numbers) unchanged.
#include "slam/core/stamp_association.h"

namespace tessera::eval {

using core::associateEvo;
using core::associateTum;
using core::IndexPairs;

}  // namespace tessera::eval
