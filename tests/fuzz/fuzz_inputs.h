#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <stdexcept>
#include <string>

namespace nbv::fuzz {

/// The loaders the fuzz targets drive (tests/fuzz/README.md), each fed one byte string the
/// way a fuzzer produces it. The same functions replay the corpus in the normal test suite
/// (corpus_regression_test.cc), so every input found by fuzzing is checked by `make test`.
///
/// Each returns the loader's verdict: "" when it accepted the input, else the text of the
/// error it threw. An error is expected when it is a std::runtime_error or
/// std::invalid_argument whose text names the file (the config, model set, calibration,
/// database or recording) or, for the ER-1 codec, says "ER-1". Everything else is a
/// finding: any other exception type propagates (std::terminate under libFuzzer), and a
/// broken property throws Finding: a raw yaml-cpp or OpenCV exception, an error that names
/// no file, or an accepted input that does not hold what the loader promises (listed at
/// each function). Crashes, sanitizer reports, hangs and memory blow-ups are findings too.
class Finding : public std::logic_error {
 public:
  using std::logic_error::logic_error;
};

using Bytes = std::span<const std::uint8_t>;

/// The experiment config (LoadExperimentConfig): the bytes up to the first NUL are the
/// YAML file, saved as <scratch>/experiments/configs/fuzz.yaml beside a link to the
/// repository's assets/ (so the example configs' relative paths resolve); every further
/// NUL-separated piece is one `--set key=value`. Accepted: the resolved YAML reloads, from
/// the same folder, to the same resolved YAML.
std::string LoadConfig(Bytes input);

/// The model-set file (LoadModelSet), saved as <scratch>/models/models.yaml beside links to
/// the mesh files of assets/models/*/. Accepted: at least one model, each mesh a file.
std::string LoadModels(Bytes input);

/// The model database reader (ModelDatabase::Load). First byte even: the rest is the file.
/// Odd: the rest is the payload, given the magic, version, size and checksum of a valid
/// file, so the fuzzer gets past the checksum. Accepted: Save, Load and Save again
/// gives the same bytes.
std::string LoadDatabase(Bytes input);

/// The stereo calibration loader (LoadStereoCalibration) on the bytes as a YAML file.
/// Accepted: the calibration passes Validate and survives Save and Load unchanged.
std::string LoadCalibration(Bytes input);

/// The replay reader (MakeReplayBackend): the bytes are recording.csv of a recording
/// folder that also holds assets/calibration/bumblebee2_320x240.yaml. Accepted: as many
/// frames as rows.
std::string LoadReplay(Bytes input);

/// The ER-1 codec: byte 0 is the opcode, byte 1 selects DecodeEr1Reply (even) or
/// DecodeEr1Command (odd) of the remaining bytes. Accepted: re-encoding the decoded
/// reply or command gives the input bytes back.
std::string DecodeEr1(Bytes input);

/// The six targets by name ("config", "models", "database", "calibration", "replay",
/// "er1"), as the corpus folders tests/fuzz/corpus/<name>/ are named. Throws
/// std::invalid_argument for another name.
using Target = std::string (*)(Bytes);
Target TargetNamed(const std::string& name);

}  // namespace nbv::fuzz
