#include "gleanmer/platform/power_architecture.h"

#include "gleanmer/cache/cache_config.h"
#include "gleanmer/config/json_reader.h"

namespace gleanmer::platform {

power::Architecture architectureOf(const SocConfig& s) {
  power::Architecture a;
  static_cast<power::ArchitectureAssumptions&>(a) = s.power_arch;
  const accel::AcceleratorConfig& ac = s.accel;
  a.number_format = ac.options.number_format;
  a.fgbg_method = ac.options.free_bases == gmmap::FreeBasesMethod::kPixelRays
                      ? power::FgbgMethod::kSegments
                      : power::FgbgMethod::kGaussians;
  a.fgbg_rays = ac.options.free_bases_rays;
  a.ss_interleave_rows = static_cast<int>(ac.ss.cost.interleave_rows);
  a.query_batch = static_cast<int>(ac.regression.batch);
  const cache::CacheConfig& c = ac.gm.cache;
  a.cache_kb = c.capacity_bytes / 1024.0;
  a.cache_line_bytes = static_cast<int>(c.line_bytes);
  if (c.capacity_bytes == 0) {
    a.cache_ways = c.ways == cache::kFullyAssociative ? 1 : static_cast<int>(c.ways);
  } else {
    a.cache_ways = static_cast<int>(cache::cacheGeometry(c).ways);
  }
  a.glb_kb = static_cast<double>(s.glb.size_bytes) / 1024.0;
  a.cpu_sram_kb = static_cast<double>(s.sram.size_bytes) / 1024.0;
  a.bus_width_bytes = static_cast<int>(s.bus.width_bytes);
  // The structural description: every number and flag of the engines, the bus and the
  // memories, by key, for the area and energy rows that name one.
  for (const config::Field<SocConfig>& f : SocConfig::fields()) {
    const std::string& key = f.spec.key;
    if (key.rfind("accel.", 0) != 0 && key.rfind("bus.", 0) != 0 &&
        key.rfind("memories.", 0) != 0) {
      continue;
    }
    const nlohmann::json v = f.get(s);
    if (v.is_boolean()) {
      a.structure[key] = v.get<bool>() ? 1 : 0;
    } else if (v.is_number()) {
      a.structure[key] = v.get<double>();
    }
  }
  return a;
}

power::Architecture architectureOfConfig(const std::string& config_file,
                                         const std::vector<std::string>& sets) {
  Config config;
  if (!config_file.empty()) {
    nlohmann::json j;
    try {
      j = config::readJsonFile(config_file, "configuration file");
    } catch (const config::JsonInputError& e) {
      throw ConfigError(e.what());
    }
    if (j.is_object() && j.contains("report_format") && j.contains("config")) j = j.at("config");
    config.loadJson(j, config_file);
  }
  for (const std::string& s : sets)
    config.set(s);
  return architectureOf(SocConfig::fromConfig(config));
}

}  // namespace gleanmer::platform
