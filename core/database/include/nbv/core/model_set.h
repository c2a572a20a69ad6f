#pragma once

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace nbv {

/// One known model M_i as a user describes it (paper Sec. III-A): a mesh, its size and
/// its prior probability P_o,i (Eq. 15).
struct ModelSpec {
  std::string name;                              ///< unique, e.g. "box2"; IsSafeName
  std::string mesh_path;                         ///< absolute path of a mesh assimp reads
  Eigen::Vector3d size_m = Eigen::Vector3d::Zero();  ///< extents along object x, y, z (m)
  double prior = 0.0;                            ///< P_o,i
  /// Outward normal, in the object frame O, of the face that tells this model apart from
  /// the others, when there is one (the box set's fourth face). Used by the adversarial
  /// operator and the greedy baseline planner; never by the information-gain planner.
  std::optional<Eigen::Vector3d> distinguishing_normal_O;

  /// The names a model may have: 1 to kMaxNameLength characters of [A-Za-z0-9_.-], the
  /// first a letter or digit (names become CSV columns, JSON keys and figure labels, so
  /// no comma, quote, space or newline). kSafeNameRule says so in words, for messages.
  static bool IsSafeName(const std::string& name);
  static constexpr int kMaxNameLength = 64;
  static constexpr const char* kSafeNameRule =
      "1 to 64 characters of A-Z a-z 0-9 _ . -, starting with a letter or digit";
};

/// The database M = {M_1, M_2, ...} as listed in a model-set YAML file. The object frame O
/// of every model has its origin at the centre of the model's bottom face, z up.
struct ModelSet {
  std::string source_path;        ///< the YAML file it was read from (absolute)
  std::vector<ModelSpec> models;  ///< in file order; index i is model M_i everywhere

  /// Throws std::invalid_argument naming the model and field when: the set is empty, a
  /// name repeats or is not ModelSpec::IsSafeName, a size is not positive, a prior is negative, or the priors
  /// do not sum to 1 within 1e-6.
  void Validate() const;
  /// A stable hash of names, sizes, priors and mesh file contents: a model database
  /// records it so that a database built from another model set is detected.
  std::string Fingerprint() const;
};

}  // namespace nbv
