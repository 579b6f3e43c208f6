#include "io/take_sample_times.h"

#include <fstream>
#include <nlohmann/json.hpp>

namespace tangible::io {

Status write_take_sample_times(const std::string& path, const std::string& take, double seconds_per_sample,
                               const std::vector<TakeSampleTime>& samples) {
  nlohmann::json j;
  j["take"] = take;
  j["seconds_per_sample"] = seconds_per_sample;
  j["samples"] = nlohmann::json::array();
  for (const TakeSampleTime& s : samples)
    j["samples"].push_back(
        {{"sample", s.sample}, {"take_time", s.take_time}, {"clip", s.clip}, {"clip_time", s.clip_time}});
  std::ofstream f(path);
  f << j.dump(2) << "\n";
  if (!f) return Error{path + ": cannot write"};
  return {};
}

}  // namespace tangible::io
