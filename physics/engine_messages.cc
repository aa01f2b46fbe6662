#include "physics/engine_messages.h"

namespace gaitlab {

namespace {
thread_local EngineMessages* current_log = nullptr;
}  // namespace

std::string one_line_message(std::string_view engine, std::string_view text) {
  std::string out(engine);
  out += ": ";
  bool space = true;  // drops leading spaces and collapses runs
  for (char c : text) {
    const bool blank = static_cast<unsigned char>(c) < 0x20 || c == 0x7f || c == ' ';
    if (blank) {
      if (!space) out += ' ';
      space = true;
    } else {
      out += c;
      space = false;
    }
    if (out.size() >= kMessageChars) {
      out += "...";
      break;
    }
  }
  while (!out.empty() && out.back() == ' ') out.pop_back();
  return out;
}

void report_engine_message(std::string_view engine, std::string_view text) {
  if (current_log == nullptr) return;
  if (current_log->count++ == 0) current_log->first = one_line_message(engine, text);
}

EngineMessageScope::EngineMessageScope(EngineMessages& log) : previous_(current_log) {
  current_log = &log;
}

EngineMessageScope::~EngineMessageScope() {
  current_log = previous_;
}

}  // namespace gaitlab
