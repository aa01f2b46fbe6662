#include "apps/viz/trajectory.h"

#include <charconv>
#include <fstream>
#include <ostream>
#include <sstream>
#include <string_view>

#include "robots/loader.h"
#include "util/format.h"
#include "util/read_file.h"

namespace gaitlab {
namespace {

namespace fs = std::filesystem;

constexpr std::string_view kMagic = "# gaitlab trajectory ";
constexpr const char* kBodyFields[] = {"x", "y", "angle", "vx", "vy", "omega"};

std::string number(double v) {
  return format_double(v);
}

// Header values are single tokens: spaces, '%' and control characters are written as %XX.
std::string encode(std::string_view s) {
  std::string out;
  for (const char c : s) {
    const auto u = static_cast<unsigned char>(c);
    if (u <= 0x20 || u == 0x7f || c == '%') {
      char buf[4];
      std::snprintf(buf, sizeof buf, "%%%02X", u);
      out += buf;
    } else {
      out += c;
    }
  }
  return out;
}

std::string decode(std::string_view s) {
  std::string out;
  for (std::size_t i = 0; i < s.size(); ++i) {
    unsigned value = 0;
    if (s[i] == '%' && i + 2 < s.size() &&
        std::from_chars(s.data() + i + 1, s.data() + i + 3, value, 16).ptr == s.data() + i + 3) {
      out += static_cast<char>(value);
      i += 2;
    } else {
      out += s[i];
    }
  }
  return out;
}

std::vector<std::string_view> split(std::string_view s, char sep) {
  std::vector<std::string_view> out;
  std::size_t start = 0;
  while (true) {
    const std::size_t end = s.find(sep, start);
    out.push_back(s.substr(start, end == std::string_view::npos ? end : end - start));
    if (end == std::string_view::npos) break;
    start = end + 1;
  }
  return out;
}

class Reader {
 public:
  explicit Reader(const fs::path& path) : path_(path) {}

  [[noreturn]] void fail(const std::string& what) const {
    throw TrajectoryError(path_.string() + ": " + what);
  }
  [[noreturn]] void fail_at(int line, const std::string& what) const {
    throw TrajectoryError(path_.string() + ":" + std::to_string(line) + ": " + what);
  }

  double parse_double(std::string_view text, int line, std::string_view what) const {
    double v = 0.0;
    const auto r = std::from_chars(text.data(), text.data() + text.size(), v);
    if (text.empty() || r.ec != std::errc() || r.ptr != text.data() + text.size()) {
      fail_at(line, std::string(what) + ": " + quote_for_message(text) + " is not a number");
    }
    return v;
  }

  TrajectoryInfo parse_info(std::string_view line) const {
    if (line.substr(0, kMagic.size()) != kMagic) {
      fail(
          "not a gaitlab trajectory (the first line must start with '# gaitlab trajectory "
          "1'); write one with simulate --trajectory");
    }
    const std::vector<std::string_view> tokens = split(line.substr(kMagic.size()), ' ');
    int version = 0;
    const std::string_view v = tokens[0];
    if (std::from_chars(v.data(), v.data() + v.size(), version).ptr != v.data() + v.size() ||
        v.empty()) {
      fail("not a gaitlab trajectory: format version " + quote_for_message(v) + " is not a number");
    }
    if (version != kTrajectoryFormatVersion) {
      fail("trajectory format version " + std::to_string(version) +
           ", but this program reads "
           "version " +
           std::to_string(kTrajectoryFormatVersion));
    }
    TrajectoryInfo info;
    bool has_robot = false, has_hash = false, has_backend = false;
    for (std::size_t i = 1; i < tokens.size(); ++i) {
      const std::string_view t = tokens[i];
      if (t.empty()) continue;
      const std::size_t eq = t.find('=');
      if (eq == std::string_view::npos)
        fail("header: " + quote_for_message(t) + " is not key=value");
      const std::string_view key = t.substr(0, eq);
      const std::string value = decode(t.substr(eq + 1));
      if (key == "robot") {
        info.robot = value;
        has_robot = true;
      } else if (key == "hash") {
        std::uint64_t h = 0;
        const std::string_view hex =
            std::string_view(value).substr(value.rfind("0x", 0) == 0 ? 2 : 0);
        if (hex.empty() || std::from_chars(hex.data(), hex.data() + hex.size(), h, 16).ptr !=
                               hex.data() + hex.size()) {
          fail("header: hash " + quote_for_message(value) + " is not a hexadecimal number");
        }
        info.robot_hash = h;
        has_hash = true;
      } else if (key == "backend") {
        info.backend = value;
        has_backend = true;
      } else if (key == "control_dt") {
        info.control_dt = parse_double(value, 1, "control_dt");
        if (!(info.control_dt > 0.0)) fail("header: control_dt must be positive");
      } else if (key == "anchoring") {
        if (value != "on" && value != "off") fail("header: anchoring must be on or off");
        info.anchoring = value == "on";
      } else if (key == "ground_height") {
        info.ground_height = parse_double(value, 1, "ground_height");
      } else if (key == "terrain_seed") {
        const std::string_view digits = value;
        const char* end = digits.data() + digits.size();
        if (digits.empty() || std::from_chars(digits.data(), end, info.terrain.seed).ptr != end) {
          fail("header: terrain_seed " + quote_for_message(value) + " is not a whole number");
        }
      } else if (key.starts_with("terrain_")) {
        double* field = key == "terrain_amplitude"    ? &info.terrain.amplitude
                        : key == "terrain_length"     ? &info.terrain.length
                        : key == "terrain_resolution" ? &info.terrain.resolution
                        : key == "terrain_roughness"  ? &info.terrain.roughness
                        : key == "terrain_start"      ? &info.terrain.start
                                                      : nullptr;
        if (field != nullptr) *field = parse_double(value, 1, std::string(key));
      }
      // Other keys are ignored, so that a later writer may add some within version 1.
    }
    if (!has_robot) fail("header: robot=FILE is missing");
    if (!has_hash) fail("header: hash=HEX is missing");
    if (!has_backend) fail("header: backend=NAME is missing");
    if (const std::string why = check_terrain_params(info.terrain); !why.empty()) {
      fail("header: " + why);
    }
    return info;
  }

  RobotDescription load_checked_robot(const TrajectoryInfo& info) const {
    std::error_code ec;
    if (!fs::is_regular_file(info.robot, ec)) {
      fail("robot file " + quote_for_message(info.robot.string(), '\'', kMessagePathLimit) +
           " (recorded in the trajectory) does not exist");
    }
    RobotDescription robot;
    try {
      robot = load_robot(info.robot);
    } catch (const LoadError& e) {
      fail(std::string("cannot load the robot it names: ") + e.what());
    }
    if (robot.hash != info.robot_hash) {
      fail("robot file " + quote_for_message(info.robot.string(), '\'', kMessagePathLimit) +
           " has changed since the trajectory was recorded "
           "(hash " +
           format_hex64(robot.hash) + ", trajectory says " + format_hex64(info.robot_hash) + ")");
    }
    return robot;
  }

  void check_columns(std::string_view line, const RobotDescription& robot) const {
    std::vector<std::string> expected = {"t"};
    for (const BodyDesc& b : robot.bodies) {
      for (const char* f : kBodyFields) expected.push_back(b.name + "." + f);
    }
    expected.push_back("contacts");
    expected.push_back("anchors");
    const std::vector<std::string_view> got = split(line, ',');
    for (std::size_t i = 0; i < expected.size(); ++i) {
      if (i >= got.size() || got[i] != expected[i]) {
        fail_at(2, "column " + std::to_string(i + 1) + ": expected '" + expected[i] + "', found " +
                       quote_for_message(i < got.size() ? got[i] : std::string_view()));
      }
    }
    if (got.size() > expected.size()) {
      fail_at(2, "expected " + std::to_string(expected.size()) + " columns, found " +
                     std::to_string(got.size()));
    }
  }

  State parse_row(std::string_view line, int n, const RobotDescription& robot) const {
    const std::vector<std::string_view> cells = split(line, ',');
    const std::size_t columns = 1 + 6 * robot.bodies.size() + 2;
    if (cells.size() != columns) {
      fail_at(n, "expected " + std::to_string(columns) + " columns, found " +
                     std::to_string(cells.size()));
    }
    State s;
    s.time = parse_double(cells[0], n, "t");
    s.bodies.resize(robot.bodies.size());
    std::size_t c = 1;
    for (BodyState& b : s.bodies) {
      for (double* field : {&b.x, &b.y, &b.angle, &b.vx, &b.vy, &b.omega}) {
        *field = parse_double(cells[c++], n, "body state");
      }
    }
    if (!cells[c].empty()) {
      for (std::string_view item : split(cells[c], ';')) {
        const std::vector<std::string_view> parts = split(item, ':');
        if (parts.size() != 4)
          fail_at(n, "contact " + quote_for_message(item) + " is not body:x:y:force");
        ContactPoint p;
        p.body = robot.find_body(parts[0]);
        if (p.body < 0) fail_at(n, "contact: " + quote_for_message(parts[0]) + " is not a body");
        p.point = {parse_double(parts[1], n, "contact x"), parse_double(parts[2], n, "contact y")};
        p.normal_force = parse_double(parts[3], n, "contact force");
        s.contacts.push_back(p);
      }
    }
    ++c;
    if (!cells[c].empty()) {
      for (std::string_view item : split(cells[c], ';')) {
        const std::vector<std::string_view> parts = split(item, ':');
        if (parts.size() != 2 && parts.size() != 3) {
          fail_at(n, "anchor " + quote_for_message(item) + " is not x:y:force");
        }
        s.anchors.push_back(
            {parse_double(parts[0], n, "anchor x"), parse_double(parts[1], n, "anchor y")});
        // Files written before anchors had a force: x:y.
        s.anchor_forces.push_back(parts.size() == 3 ? parse_double(parts[2], n, "anchor force")
                                                    : 0.0);
      }
    }
    return s;
  }

 private:
  fs::path path_;
};

}  // namespace

void write_trajectory_header(std::ostream& out, const TrajectoryInfo& info,
                             const RobotDescription& robot) {
  const fs::path robot_path = fs::absolute(info.robot).lexically_normal();
  out << kMagic << kTrajectoryFormatVersion << " robot=" << encode(robot_path.string())
      << " hash=" << format_hex64(info.robot_hash) << " backend=" << encode(info.backend)
      << " control_dt=" << number(info.control_dt)
      << " anchoring=" << (info.anchoring ? "on" : "off")
      << " ground_height=" << number(info.ground_height);
  if (info.terrain.amplitude != 0.0) {
    const TerrainParams& t = info.terrain;
    out << " terrain_seed=" << t.seed << " terrain_amplitude=" << number(t.amplitude)
        << " terrain_length=" << number(t.length) << " terrain_resolution=" << number(t.resolution)
        << " terrain_roughness=" << number(t.roughness) << " terrain_start=" << number(t.start);
  }
  out << '\n';
  out << "t";
  for (const BodyDesc& b : robot.bodies) {
    for (const char* field : kBodyFields) out << ',' << b.name << '.' << field;
  }
  out << ",contacts,anchors\n";
}

void write_trajectory_row(std::ostream& out, const RobotDescription& robot, const State& state) {
  out << number(state.time);
  for (const BodyState& s : state.bodies) {
    for (double v : {s.x, s.y, s.angle, s.vx, s.vy, s.omega}) out << ',' << number(v);
  }
  out << ',';
  for (std::size_t i = 0; i < state.contacts.size(); ++i) {
    const ContactPoint& p = state.contacts[i];
    out << (i ? ";" : "") << robot.bodies[p.body].name << ':' << number(p.point.x) << ':'
        << number(p.point.y) << ':' << number(p.normal_force);
  }
  out << ',';
  for (std::size_t i = 0; i < state.anchors.size(); ++i) {
    out << (i ? ";" : "") << number(state.anchors[i].x) << ':' << number(state.anchors[i].y) << ':'
        << number(i < state.anchor_forces.size() ? state.anchor_forces[i] : 0.0);
  }
  out << '\n';
}

Trajectory read_trajectory(const fs::path& path) {
  std::string text;
  try {
    text = read_file_bounded(path, kDataFileLimit);
  } catch (const FileReadError& e) {
    Reader(path).fail("cannot read the trajectory file: " + e.reason());
  }
  std::istringstream in(text);
  return read_trajectory(in, path);
}

Trajectory read_trajectory(std::istream& in, const fs::path& path) {
  const Reader reader(path);
  std::string line;
  if (!std::getline(in, line)) reader.fail("empty file, not a gaitlab trajectory");
  Trajectory t;
  t.info = reader.parse_info(line);
  t.robot = reader.load_checked_robot(t.info);
  if (!std::getline(in, line)) reader.fail_at(2, "the column header is missing");
  reader.check_columns(line, t.robot);
  int n = 2;
  while (std::getline(in, line)) {
    ++n;
    if (line.empty()) continue;
    t.states.push_back(reader.parse_row(line, n, t.robot));
    if (t.states.size() > 1 && !(t.states.back().time > t.states[t.states.size() - 2].time)) {
      reader.fail_at(n, "time does not increase");
    }
  }
  if (in.bad()) reader.fail("read error");
  if (t.states.empty()) reader.fail("no rows: the trajectory holds no state");
  return t;
}

}  // namespace gaitlab
