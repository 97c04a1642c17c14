#pragma once
// The exposure gain between two frames: auto-exposure (Kinect-class cameras, and the synthetic
// sensor's exposure walk, datasets/synth/sensor_model.h) scales every intensity of a frame by a
// common factor. The photometric residual r_I = I_prev(W(x)) - I_cur(x) of eq. 7 then has a
// component that no motion explains; because the image's brightness varies smoothly (light
// fall-off on a floor, vignetting), Gauss-Newton absorbs part of it as motion. Measured on the
// rendered `static` preset (docs/track.md, "Session 15"): dense-static (with its grey blur)
// drifts 5.8 cm in 4 s with the sensor's exposure walk, 0.29 cm with the walk compensated here,
// 0.38 cm when the preset is rendered without the walk.
//
// The gain g is estimated once per frame pair before stage 3 from the warm-start motion, as the
// median of log(I_prev(W(x)) / I_cur(x)) over pixels that the warm start aligns in depth and
// that lie in flat intensity (where a small misalignment barely changes the intensity), and
// applied as I_cur -> g I_cur in every photometric residual against the previous frame
// (PyramidLevel::exposure_gain, collectPixels).
#include "slam/core/se3.h"
#include "slam/track/frame_pyramid.h"
#include "slam/track/track_options.h"

namespace tessera::track {

struct ExposureGain {
  double gain = 1.0;  ///< multiplies the current frame's intensities (1 when not estimated)
  int samples = 0;    ///< pixels in the median (0: too few, gain 1)
};

/// The gain of `cur` relative to `prev` on level o.exposure_gain_level (clamped to the
/// coarsest), warping cur's pixels into prev with T_prev_cur. Needs at least 50 pixels, else
/// gain 1 and samples 0. Deterministic (one thread, row order).
ExposureGain estimateExposureGain(const FramePyramid& prev, const FramePyramid& cur,
                                  const core::SE3& T_prev_cur, const TrackOptions& o);

/// With o.estimate_exposure_gain and a previous pyramid: estimates cur's gain against it and
/// stores it on cur's levels (FramePyramid::setExposureGain). Returns the gain (1 otherwise).
double compensateExposure(const FramePyramid* prev, FramePyramid& cur, const core::SE3& T_prev_cur,
                          const TrackOptions& o);

}  // namespace tessera::track
