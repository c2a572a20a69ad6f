#include "nbv/experiments/run_profile.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

namespace nbv::experiments {
namespace {

std::string ProfileNumber(double v) {
  if (!std::isfinite(v)) return "null";
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.6g", v);
  return buf;
}

double Share(double total_s, double wall_s) { return wall_s > 0 ? total_s / wall_s : NAN; }

double OtherS(const RunProfile& p) { return std::max(0.0, p.wall_s - p.stages.TopLevelTotalS()); }

}  // namespace

std::string ProfileJson(const RunProfile& p, int indent) {
  const std::string pad(indent, ' ');
  std::ostringstream os;
  os << pad << "\"wall_s\": " << ProfileNumber(p.wall_s);
  for (const StageTimes::Stage& s : p.stages.stages()) {
    os << ",\n"
       << pad << "\"" << s.name << "\": {\"total_s\": " << ProfileNumber(s.total_s())
       << ", \"calls\": " << s.calls << ", \"mean_ms\": " << ProfileNumber(s.mean_ms())
       << ", \"share\": " << ProfileNumber(Share(s.total_s(), p.wall_s)) << "}";
  }
  const double other = OtherS(p);
  os << ",\n"
     << pad << "\"other\": {\"total_s\": " << ProfileNumber(other)
     << ", \"calls\": null, \"mean_ms\": null, \"share\": "
     << ProfileNumber(Share(other, p.wall_s))
     << "}\n";
  return os.str();
}

std::string ProfileTable(const RunProfile& p) {
  std::ostringstream os;
  char line[160];
  std::snprintf(line, sizeof(line), "%-32s %10s %8s %10s %7s\n", "stage", "total (s)", "calls",
                "mean (ms)", "share");
  os << line;
  for (const StageTimes::Stage& s : p.stages.stages()) {
    const std::string name =
        s.top_level() ? s.name : "  " + s.name.substr(s.name.find('/') + 1);
    std::snprintf(line, sizeof(line), "%-32s %10.2f %8lld %10.2f %6.1f%%\n", name.c_str(),
                  s.total_s(), s.calls, s.mean_ms(), 100.0 * Share(s.total_s(), p.wall_s));
    os << line;
  }
  const double other = OtherS(p);
  std::snprintf(line, sizeof(line), "%-32s %10.2f %8s %10s %6.1f%%\n", "other", other, "", "",
                100.0 * Share(other, p.wall_s));
  os << line;
  std::snprintf(line, sizeof(line), "%-32s %10.2f\n", "wall", p.wall_s);
  os << line;
  return os.str();
}

}  // namespace nbv::experiments
