#include "physics/world.h"

#include "physics/registry.h"
#include "robots/loader.h"
#include "util/format.h"
#include "util/toml_table.h"

namespace gaitlab {

namespace {

// "ode.solver" -> the ode schema and "solver".
void apply_engine_option(WorldSettings& world, const Setting& s, std::string_view context) {
  const std::size_t dot = s.key.find('.');
  const std::string engine = s.key.substr(0, dot);
  const SchemaBase* schema = engine_option_schema(engine);
  if (schema == nullptr) {
    const std::string guess = closest(engine, backend_names());
    std::string known;
    for (const std::string& name : backend_names()) known += (known.empty() ? "" : ", ") + name;
    throw SettingError((s.where.empty() ? "" : s.where + ": ") +
                       (context.empty() ? "" : std::string(context) + ": ") +
                       quote_for_message(s.key, '\0') + ": unknown engine " + in_quotes(engine) +
                       (guess.empty() ? "" : " (did you mean " + in_quotes(guess) + "?)") +
                       "; known: " + known);
  }
  const Setting option{s.key.substr(dot + 1), s.value, s.where};
  const std::string table = context.empty() ? engine : std::string(context) + "." + engine;
  const Value checked = schema->check(option, table);
  world.engine.set({s.key, checked, s.where});
}

}  // namespace

void apply_world_settings(WorldSettings& world, std::span<const Setting> settings,
                          std::string_view context) {
  std::vector<Setting> neutral;
  for (const Setting& s : settings) {
    if (s.key.find('.') != std::string::npos) {
      apply_engine_option(world, s, context);
    } else {
      neutral.push_back(s);
    }
  }
  world_schema().apply(world, neutral, context);
}

void set_engine_option(WorldSettings& world, std::string_view key, Value value) {
  const Setting s{std::string(key), std::move(value), ""};
  apply_world_settings(world, std::span<const Setting>(&s, 1), "");
}

WorldSettings world_for(const RobotDescription& robot) {
  WorldSettings world;
  try {
    apply_world_settings(world, robot.world, "world");
  } catch (const SettingError& e) {
    throw LoadError(e.what());
  }
  return world;
}

Setting engine_option_argument(std::string_view text, std::string_view where) {
  const std::size_t eq = text.find('=');
  const std::string key(text.substr(0, eq));
  if (eq == std::string_view::npos || key.find('.') == std::string::npos) {
    throw SettingError((where.empty() ? "" : std::string(where) + " ") +
                       quote_for_message(text, '\0') +
                       ": expected ENGINE.KEY=VALUE, e.g. ode.solver=quickstep");
  }
  return {key, parse_value_text(text.substr(eq + 1)), std::string(where)};
}

std::string describe_engine_options() {
  std::string out;
  for (const std::string& name : backend_names()) {
    if (const SchemaBase* schema = engine_option_schema(name)) {
      out += schema->describe(name + ".");
    }
  }
  return out;
}

}  // namespace gaitlab
