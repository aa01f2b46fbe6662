#include "physics/registry.h"

#include <stdexcept>

#include "physics/box2d/box2d_backend.h"
#include "physics/box2d/box2d_options.h"
#include "physics/bullet/bullet_backend.h"
#include "physics/bullet/bullet_options.h"
#include "physics/mujoco/mujoco_backend.h"
#include "physics/mujoco/mujoco_options.h"
#include "physics/ode/ode_backend.h"
#include "physics/ode/ode_options.h"
#include "util/format.h"

namespace gaitlab {

namespace {
struct Entry {
  std::string name;
  std::unique_ptr<PhysicsBackend> (*make)();
  const SchemaBase& (*options)();
  BareLoop bare_loop = nullptr;  // optional
};

// One line per engine.
const std::vector<Entry>& entries() {
  static const std::vector<Entry> all = {
      {"box2d", &make_box2d_backend, []() -> const SchemaBase& { return box2d_option_schema(); },
       &box2d_bare_loop},
      {"ode", &make_ode_backend, []() -> const SchemaBase& { return ode_option_schema(); },
       &ode_bare_loop},
      {"bullet", &make_bullet_backend, []() -> const SchemaBase& { return bullet_option_schema(); },
       &bullet_bare_loop},
      {"mujoco", &make_mujoco_backend, []() -> const SchemaBase& { return mujoco_option_schema(); },
       &mujoco_bare_loop},
  };
  return all;
}

const Entry* find(std::string_view name) {
  for (const Entry& e : entries()) {
    if (e.name == name) return &e;
  }
  return nullptr;
}

const Entry& entry(std::string_view name) {
  if (const Entry* e = find(name)) return *e;
  std::string known;
  for (const Entry& e : entries()) known += (known.empty() ? "" : ", ") + e.name;
  throw std::invalid_argument("unknown backend " + quote_for_message(name) + " (known: " + known +
                              ")");
}
}  // namespace

const std::vector<std::string>& backend_names() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> out;
    for (const Entry& e : entries()) out.push_back(e.name);
    return out;
  }();
  return names;
}

std::unique_ptr<PhysicsBackend> make_backend(std::string_view name) {
  return entry(name).make();
}

const SchemaBase* engine_option_schema(std::string_view name) {
  const Entry* e = find(name);
  return e != nullptr ? &e->options() : nullptr;
}

BareLoop bare_loop(std::string_view name) {
  return entry(name).bare_loop;
}

}  // namespace gaitlab
