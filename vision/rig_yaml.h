// The camera-rig calibration file: every camera of a rig in one YAML document.
//
//   # frames and units as in vision/camera.h
//   cameras:
//     - name: cam0
//       image_size_px: [640, 480]
//       intrinsics: {fx_px: 415.7, fy_px: 415.7, cx_px: 319.5, cy_px: 239.5}
//       X_WC:                                # camera pose in the world (x right, y down, z fwd)
//         p_WC_m: [1.2, -1.8, 3.0]
//         R_WC: [[..3..], [..3..], [..3..]]  # rows; columns are the camera axes in W
//       P: [[..4..], [..4..], [..4..]]       # K [R_CW | p_CW], rows
//
// rigToYaml writes all three (P is derived, for users of other tools). readRigYaml accepts a
// camera given by intrinsics + X_WC (P, if present too, must agree to 1e-6 relative), or by P
// alone (decomposed into K, R and the centre; a zero-skew K is required). Names must be unique.
// Errors name the file, the camera and the field.
#pragma once

#include <string>

#include "vision/camera.h"

namespace ttlab::vision {

// The file's text; callers write it through experiments/harness/atomic_file.h.
std::string rigToYaml(const CameraRig& rig);

// Throws std::runtime_error "<path>: <camera>: <field>: <problem>" on bad input.
CameraRig readRigYaml(const std::string& path);
CameraRig rigFromYaml(const std::string& text, const std::string& source);

// Splits P (3x4, any non-zero scale) into a camera; throws if the left 3x3 is singular or K
// has skew. Exposed for tests and tools that only have projection matrices.
Camera cameraFromProjection(const std::string& name, const Eigen::Matrix<double, 3, 4>& P,
                            int width_px, int height_px);

}  // namespace ttlab::vision
