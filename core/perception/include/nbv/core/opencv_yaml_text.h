#pragma once

#include <string>
#include <string_view>

namespace nbv {

/// Checks the text of an OpenCV FileStorage YAML file before cv::FileStorage reads it, for
/// the one shape every calibration has (what FileStorage writes): an optional `%YAML:1.x`
/// line, an optional `---` line, then one block map of keys starting at column 0.
///
/// Why: OpenCV 4.6's YAMLParser::parse (modules/core/src/persistence_yml.cpp) never
/// returns once it has left the first document's root collection before the end of the
/// file and then meets a line starting with `-` but not `---`: its loop over directives
/// and `---` neither advances on such a line nor rejects it. The first document is left
/// through a `...` line, or through a line indented less than the root (a root after
/// `---` on the same line, or an indented first key). With the root a block map at
/// column 0 and no `...` line, only the end of the file ends it. Control bytes are
/// rejected because OpenCV reads lines with fgets and measures them with strlen: a NUL
/// ends a line early and merges it with the next, a lone CR ends a line for the parser,
/// so its lines would not be the ones checked here. A line starting with an empty key
/// (`   :`) is rejected: OpenCV 4.6's parseKey then builds a string of negative length and
/// throws std::length_error.
///
/// Returns "" when the text has that shape, else "line N: <what is wrong>; <what is
/// allowed>" for the first problem.
std::string FindOpenCvYamlTextProblem(std::string_view text);

}  // namespace nbv
