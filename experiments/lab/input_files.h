// Parsers of the data files users hand the CLI, as text in and checked values out, so that every
// one of them is tested and fuzzed without the CLI around it (tests/fuzz/fuzz_entries.h).
//
// Demonstrations CSV (`ttlab promp train`): header `demo,t,<one column per DoF>`, rows grouped by
// demo (a demo's rows are contiguous), t in seconds, non-decreasing within a demo and with a
// positive duration, at least 2 rows per demo. An empty or "nan" DoF field is a missing sample;
// Inf and magnitudes above 1e100 are errors (the learning's sums of squares would overflow).
//
// ProMP model JSON ("format": "ttlab-promp-1", written by `ttlab promp train`): basis {num_rbf,
// rbf_width, poly_degree, size}, dofs (names), mu_w (KD, DoF-major), Sigma_w (KD x KD rows,
// symmetric positive semi-definite), Sigma_y (D x D rows, symmetric positive definite), training,
// and for conditioned models a `conditioned_on` list.
//
// Detections CSV (`ttlab vision triangulate`): columns frame,camera,u,v (others ignored); frame
// an integer >= 0, camera a name in the rig, u and v finite pixels; one row per camera per frame.
//
// Every problem is a std::runtime_error whose message starts with the source's name (and
// ":<line>:<column>" where a row is at fault): the CLI exits 1 with it.
#pragma once

#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/promp/promp.h"
#include "core/promp/promp_learning.h"
#include "vision/camera.h"
#include "vision/consensus.h"

namespace ttlab::experiments {

struct DemoSet {
  std::vector<std::string> dof_names;
  std::vector<Demonstration> demos;
};

DemoSet parseDemonstrations(const std::string& text, const std::string& source);

// A loaded ProMP model: the ProMP plus the JSON it came from (names, stats, history are kept).
struct PrompModel {
  nlohmann::json doc;
  std::vector<std::string> dof_names;
  std::unique_ptr<ProMP> promp;
};

inline constexpr const char* kPrompFormat = "ttlab-promp-1";

PrompModel parsePrompModel(const std::string& text, const std::string& source);

// Detections per frame, frames in increasing order; observation camera indices refer to `rig`.
using DetectionFrames = std::map<long long, std::vector<vision::Observation>>;

DetectionFrames parseDetections(const std::string& text, const std::string& source,
                                const vision::CameraRig& rig);

}  // namespace ttlab::experiments
