#include "nbv/core/stage_times.h"

#include "nbv/core/check.h"

namespace nbv {

int StageTimes::Register(std::string_view name) {
  for (size_t i = 0; i < stages_.size(); ++i) {
    if (stages_[i].name == name) return static_cast<int>(i);
  }
  stages_.push_back(Stage{std::string(name)});
  return static_cast<int>(stages_.size()) - 1;
}

void StageTimes::Add(int index, Clock::duration elapsed) {
  NBV_DEMAND(index >= 0 && index < static_cast<int>(stages_.size()),
             "StageTimes::Add: stage index out of range");
  stages_[index].total += elapsed;
  ++stages_[index].calls;
}

void StageTimes::Add(std::string_view name, Clock::duration elapsed) {
  Add(Register(name), elapsed);
}

const StageTimes::Stage* StageTimes::Find(std::string_view name) const {
  for (const Stage& s : stages_) {
    if (s.name == name) return &s;
  }
  return nullptr;
}

double StageTimes::TopLevelTotalS() const {
  double sum = 0.0;
  for (const Stage& s : stages_) sum += s.top_level() ? s.total_s() : 0.0;
  return sum;
}

}  // namespace nbv
