#include "fuzz_inputs.h"

#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <optional>
#include <sstream>
#include <vector>

#include <opencv2/core.hpp>
#include <yaml-cpp/exceptions.h>

#include "nbv/core/internal/binary_io.h"
#include "nbv/core/model_database.h"
#include "nbv/core/recording.h"
#include "nbv/core/stereo_calibration.h"
#include "nbv/experiments/experiment_config.h"
#include "nbv/experiments/model_set_yaml.h"
#include "nbv/hw/er1_protocol.h"

namespace nbv::fuzz {
namespace fs = std::filesystem;
namespace {

// A private folder for the files the loaders read, made once per process and removed at
// exit: configs/ beside a link to the repository's assets/, models/ with links to every
// mesh of assets/models/*/, replay/ with a calibration. Nothing is written to the tree.
class Scratch {
 public:
  Scratch() {
    std::string pattern = (fs::temp_directory_path() / "nbv_fuzz_XXXXXX").string();
    if (mkdtemp(pattern.data()) == nullptr) throw std::runtime_error("fuzz: mkdtemp failed");
    root_ = pattern;
    const fs::path assets = fs::path(NBV_SOURCE_DIR) / "assets";
    fs::create_directories(root_ / "experiments" / "configs");
    fs::create_directories(root_ / "build");
    fs::create_directory_symlink(assets, root_ / "assets");
    fs::create_directories(root_ / "models");
    for (const auto& set : fs::directory_iterator(assets / "models")) {
      for (const auto& file : fs::directory_iterator(set.path())) {
        if (file.path().extension() != ".obj") continue;
        fs::create_symlink(file.path(), root_ / "models" / file.path().filename());
      }
    }
    fs::create_directories(root_ / "replay");
    fs::copy_file(assets / "calibration" / "bumblebee2_320x240.yaml",
                  root_ / "replay" / "calibration.yaml");
  }
  ~Scratch() {
    std::error_code ec;
    fs::remove_all(root_, ec);
  }
  const fs::path& root() const { return root_; }

 private:
  fs::path root_;
};

const fs::path& ScratchRoot() {
  static const Scratch scratch;
  return scratch.root();
}

void WriteFile(const fs::path& path, std::string_view bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  if (!out) throw Finding("fuzz: cannot write " + path.string());
}

std::string ReadFile(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

std::string_view AsText(Bytes input) {
  return {reinterpret_cast<const char*>(input.data()), input.size()};
}

// Runs `load`; returns "" when it returns, the error text when it throws an expected error
// that contains one of `names`. Raw library exceptions and unnamed errors are findings.
template <typename F>
std::string Verdict(const std::vector<std::string>& names, F&& load) {
  auto expected = [&names](const std::exception& e) {
    const std::string text = e.what();
    for (const std::string& name : names) {
      if (text.find(name) != std::string::npos) return text;
    }
    throw Finding("error names none of '" + names.front() + "'...: " + text);
  };
  try {
    load();
    return "";
  } catch (const Finding&) {
    throw;
  } catch (const YAML::Exception& e) {
    throw Finding(std::string("raw yaml-cpp exception reached the caller: ") + e.what());
  } catch (const cv::Exception& e) {
    throw Finding(std::string("raw OpenCV exception reached the caller: ") + e.what());
  } catch (const std::invalid_argument& e) {
    return expected(e);
  } catch (const std::runtime_error& e) {
    return expected(e);
  }
}

// The resolved YAML without its first line ("# resolved from <path>").
std::string WithoutHeader(const std::string& resolved) {
  return resolved.substr(std::min(resolved.size(), resolved.find('\n') + 1));
}

}  // namespace

std::string LoadConfig(Bytes input) {
  const std::string_view text = AsText(input);
  std::vector<std::string> overrides;
  const size_t end = std::min(text.size(), text.find('\0'));
  for (size_t at = end; at < text.size();) {
    const size_t next = std::min(text.size(), text.find('\0', at + 1));
    overrides.emplace_back(text.substr(at + 1, next - at - 1));
    at = next;
  }
  const fs::path dir = ScratchRoot() / "experiments" / "configs";
  const fs::path path = dir / "fuzz.yaml";
  WriteFile(path, text.substr(0, end));
  // An error names the file, or the --set it is about.
  std::optional<experiments::ExperimentConfig> first;
  const std::string verdict = Verdict({"fuzz.yaml", "--set '"}, [&] {
    first = experiments::LoadExperimentConfig(path, overrides);
  });
  if (!verdict.empty()) return verdict;
  const fs::path again = dir / "fuzz_resolved.yaml";
  WriteFile(again, first->resolved_yaml);
  const std::string reload = Verdict({"fuzz_resolved.yaml"}, [&] {
    const experiments::ExperimentConfig second = experiments::LoadExperimentConfig(again);
    if (WithoutHeader(second.resolved_yaml) != WithoutHeader(first->resolved_yaml)) {
      throw Finding("the resolved config reloads to a different one:\n" + first->resolved_yaml +
                    "\n--- became ---\n" + second.resolved_yaml);
    }
  });
  if (!reload.empty()) throw Finding("the resolved config does not reload: " + reload);
  return "";
}

std::string LoadModels(Bytes input) {
  const fs::path path = ScratchRoot() / "models" / "models.yaml";
  WriteFile(path, AsText(input));
  return Verdict({"models.yaml"}, [&] {
    const ModelSet set = experiments::LoadModelSet(path);
    if (set.models.empty()) throw Finding("model set accepted with no models");
    for (const ModelSpec& m : set.models) {
      if (!fs::is_regular_file(m.mesh_path)) {
        throw Finding("model '" + m.name + "' accepted with mesh '" + m.mesh_path +
                      "', not a file");
      }
    }
  });
}

std::string LoadDatabase(Bytes input) {
  const fs::path path = ScratchRoot() / "database.nbvdb";
  if (input.empty()) {
    WriteFile(path, "");
  } else if (input[0] % 2 == 0) {
    WriteFile(path, AsText(input.subspan(1)));
  } else {
    const std::string_view payload = AsText(input.subspan(1));
    std::ostringstream file(std::ios::binary);
    file.write("NBVMDB01", 8);
    internal::WritePod<std::uint32_t>(file, ModelDatabase::kFormatVersion);
    internal::WritePod<std::uint64_t>(file, payload.size());
    file.write(payload.data(), static_cast<std::streamsize>(payload.size()));
    internal::WritePod<std::uint64_t>(file, internal::Fnv1a64(payload.data(), payload.size()));
    WriteFile(path, file.str());
  }
  return Verdict({"database.nbvdb"}, [&] {
    const ModelDatabase db = ModelDatabase::Load(path);
    const fs::path copy = ScratchRoot() / "database_saved.nbvdb";
    db.Save(copy);
    const std::string saved = ReadFile(copy);
    ModelDatabase::Load(copy).Save(copy);
    if (ReadFile(copy) != saved) throw Finding("database changes on Save, Load, Save");
  });
}

std::string LoadCalibration(Bytes input) {
  const fs::path path = ScratchRoot() / "calibration.yaml";
  WriteFile(path, AsText(input));
  return Verdict({"calibration.yaml"}, [&] {
    const StereoCalibration c = LoadStereoCalibration(path);
    try {
      c.Validate();
    } catch (const std::invalid_argument& e) {
      throw Finding(std::string("calibration accepted that fails Validate: ") + e.what());
    }
    const fs::path copy = ScratchRoot() / "calibration_saved.yaml";
    SaveStereoCalibration(c, copy);
    const StereoCalibration back = LoadStereoCalibration(copy);
    if (back.size != c.size || back.K != c.K || back.baseline_m != c.baseline_m) {
      throw Finding("calibration changes on Save and Load");
    }
  });
}

std::string LoadReplay(Bytes input) {
  const fs::path dir = ScratchRoot() / "replay";
  WriteFile(dir / "recording.csv", AsText(input));
  return Verdict({(dir / "recording.csv").string()}, [&] {
    std::unique_ptr<Backend> replay = MakeReplayBackend(dir);
    (void)replay->base().GetOdometry();
    (void)replay->base().IsIdle();
    (void)replay->X_BC();
    (void)RecordingDuration(dir);
  });
}

std::string DecodeEr1(Bytes input) {
  if (input.size() < 2) return "too short for an opcode and a selector";
  const auto opcode = static_cast<hw::Er1Opcode>(input[0]);
  const Bytes bytes = input.subspan(2);
  return Verdict({"ER-1"}, [&] {
    if (input[1] % 2 == 0) {
      const hw::Er1Reply reply = hw::DecodeEr1Reply(opcode, bytes);
      const std::vector<std::uint8_t> back = hw::EncodeEr1Reply(reply.status, reply.data);
      if (!std::equal(back.begin(), back.end(), bytes.begin(), bytes.end())) {
        throw Finding("ER-1 reply re-encodes to " + hw::ToHex(back) + ", was " +
                      hw::ToHex(bytes));
      }
      if (reply.data.size() == 2 || reply.data.size() == 4) (void)reply.Value();
    } else {
      const hw::Er1Command command = hw::DecodeEr1Command(bytes);
      const std::vector<std::uint8_t> back = hw::EncodeEr1Command(command);
      if (!std::equal(back.begin(), back.end(), bytes.begin(), bytes.end())) {
        throw Finding("ER-1 command " + command.ToString() + " re-encodes to " +
                      hw::ToHex(back) + ", was " + hw::ToHex(bytes));
      }
    }
  });
}

Target TargetNamed(const std::string& name) {
  if (name == "config") return LoadConfig;
  if (name == "models") return LoadModels;
  if (name == "database") return LoadDatabase;
  if (name == "calibration") return LoadCalibration;
  if (name == "replay") return LoadReplay;
  if (name == "er1") return DecodeEr1;
  throw std::invalid_argument("fuzz target '" + name +
                              "' is not one of config, models, database, calibration, "
                              "replay, er1");
}

}  // namespace nbv::fuzz
