#include "nbv/experiments/model_set_yaml.h"

#include <filesystem>
#include <set>
#include <sstream>
#include <stdexcept>

#include <yaml-cpp/yaml.h>

#include "yaml_errors.h"

namespace nbv::experiments {
namespace fs = std::filesystem;

ModelSet LoadModelSet(const std::string& path) {
  const YAML::Node root = internal::LoadYamlFile(path);
  ModelSet set;
  set.source_path = fs::absolute(path).lexically_normal().string();
  const fs::path dir = fs::path(set.source_path).parent_path();
  internal::RequireKeys(path, root, "", {"models"}, {"models"});
  const YAML::Node models = root["models"];
  if (!models.IsSequence() || models.size() == 0) {
    internal::Fail(path, models, "key 'models' must be a non-empty list of models");
  }
  for (size_t i = 0; i < models.size(); ++i) {
    const YAML::Node m = models[i];
    const std::string where = "models[" + std::to_string(i) + "]";
    if (!m.IsMap()) internal::Fail(path, m, where + " must be a map with name, mesh, size, prior");
    internal::RequireKeys(path, m, where, {"name", "mesh", "size", "prior"},
                          {"name", "mesh", "size", "prior", "distinguishing_normal"});
    ModelSpec spec;
    spec.name = internal::Get<std::string>(path, m, where, "name");
    if (!ModelSpec::IsSafeName(spec.name)) {
      internal::Fail(path, m["name"], where + ".name '" + spec.name + "' is not allowed: " +
                                          ModelSpec::kSafeNameRule + " (names become CSV "
                                          "columns and figure labels)");
    }
    const std::string mesh = internal::Get<std::string>(path, m, where, "mesh");
    fs::path mesh_path = fs::path(mesh).is_absolute() ? fs::path(mesh) : dir / mesh;
    spec.mesh_path = mesh_path.lexically_normal().string();
    if (!fs::exists(spec.mesh_path)) {
      internal::Fail(path, m["mesh"], where + ".mesh: file '" + spec.mesh_path + "' does not exist");
    }
    if (!fs::is_regular_file(spec.mesh_path)) {
      internal::Fail(path, m["mesh"], where + ".mesh: '" + spec.mesh_path +
                                          "' is not a regular file (a directory?); give a mesh file");
    }
    spec.size_m = internal::GetVector3(path, m, where, "size");
    spec.prior = internal::Get<double>(path, m, where, "prior");
    if (m["distinguishing_normal"]) {
      Eigen::Vector3d n = internal::GetVector3(path, m, where, "distinguishing_normal");
      if (n.norm() < 1e-9) {
        internal::Fail(path, m["distinguishing_normal"],
                       where + ".distinguishing_normal must be a non-zero vector");
      }
      spec.distinguishing_normal_O = n.normalized();
    }
    set.models.push_back(spec);
  }
  try {
    set.Validate();
  } catch (const std::invalid_argument& e) {
    throw std::runtime_error(e.what());
  }
  return set;
}

}  // namespace nbv::experiments
