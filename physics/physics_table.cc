#include "physics/physics_table.h"

#include "physics/registry.h"
#include "physics/world.h"

namespace gaitlab {

std::vector<Setting> read_physics_table(const TomlTable& root) {
  const toml::table* t = root.table("physics");
  if (t == nullptr) return {};
  std::vector<Setting> out = settings_of(*t, root.source());
  std::vector<std::string> keys = world_schema().keys();
  keys.insert(keys.end(), backend_names().begin(), backend_names().end());
  TomlTable(*t, root.source(), "physics").check_keys(keys);  // at the key's own position
  for (auto&& [key, node] : *t) {
    const toml::table* engine = node.as_table();
    if (engine == nullptr) continue;
    TomlTable(*engine, root.source(), "physics." + std::string(key.str()))
        .check_keys(engine_option_schema(key.str())->keys());
    const std::vector<Setting> more =
        settings_of(*engine, root.source(), std::string(key.str()) + ".");
    out.insert(out.end(), more.begin(), more.end());
  }
  WorldSettings check;
  apply_world_settings(check, out, "physics");
  return out;
}

WorldSettings physics_world(std::span<const Setting> physics) {
  WorldSettings w;
  apply_world_settings(w, physics, "physics");
  return w;
}

WorldSettings physics_world(const RobotDescription& robot, std::span<const Setting> physics) {
  WorldSettings w = world_for(robot);
  apply_world_settings(w, physics, "physics");
  return w;
}

std::vector<Setting> resolved_physics(const RobotDescription& robot,
                                      std::span<const Setting> physics) {
  const WorldSettings w = physics_world(robot, physics);
  std::vector<Setting> all = world_schema().settings(w);
  all.insert(all.end(), w.engine.all().begin(), w.engine.all().end());
  return all;
}

std::string physics_keys_toml(std::span<const Setting> physics) {
  std::string out;
  for (const Setting& p : physics) {
    if (p.key.find('.') == std::string::npos) out += p.key + " = " + to_toml_text(p.value) + "\n";
  }
  return out;
}

std::string physics_engine_tables_toml(std::span<const Setting> physics) {
  const WorldSettings w = physics_world(physics);
  std::string out;
  std::string engine;
  for (const Setting& s : w.engine.all()) {
    const std::size_t dot = s.key.find('.');
    if (s.key.substr(0, dot) != engine) {
      engine = s.key.substr(0, dot);
      out += "\n[physics." + engine + "]\n";
    }
    out += s.key.substr(dot + 1) + " = " + to_toml_text(s.value) + "\n";
  }
  return out;
}

void hash_physics(Fnv1a& hash, std::span<const Setting> physics) {
  const WorldSettings w = physics_world(physics);
  world_schema().hash(hash, w);
  for (const Setting& s : w.engine.all()) {
    hash.str(s.key);
    hash.str(to_toml_text(s.value));
  }
}

}  // namespace gaitlab
