#pragma once
// Which ground-truth objects are visible in a frame (the tracked fraction of object ATE counts
// only the frames where an object is visible and moving).
#include <vector>

namespace tessera::eval {

/// The ground-truth ids visible in one frame (for example the nonzero ids of its GT mask).
struct FrameVisibility {
  double stamp = 0.0;
  std::vector<int> ids;  ///< ascending
};

}  // namespace tessera::eval
