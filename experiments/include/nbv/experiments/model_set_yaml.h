#pragma once

#include <string>

#include "nbv/core/model_set.h"

namespace nbv::experiments {

/// Reads a model-set YAML file:
///
///     models:
///       - name: box1
///         mesh: box1.obj              # relative to this file, or absolute
///         size: [0.30, 0.30, 0.40]    # extents along object x, y, z (m)
///         prior: 0.25
///         distinguishing_normal: [1, 0, 0]   # optional, object frame
///
/// and validates it (ModelSet::Validate) and that each mesh file exists. Throws
/// std::runtime_error naming the file, the line, the key and what is allowed.
ModelSet LoadModelSet(const std::string& path);

}  // namespace nbv::experiments
