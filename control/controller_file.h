// Controller files: a trained network and the robot it was made for, as TOML a user can read.
//
//   # gaitlab controller
//   format = 1
//   checksum = "fnv1a64:3f5a9c0e12b7d4e6"   # FNV-1a 64 of the file without this line
//
//   [robot]
//   name = "humanoid"
//   hash = "0x5c1f0e2d9a8b7c6d"     # RobotDescription::hash, 16 hex digits
//
//   [network]
//   layers = [26, 74, 26]           # optional: input, hidden..., output; checked if present
//   hidden = [74]
//   activation = "sigmoid"          # sigmoid | tanh
//   features = "seed26"             # seed26 | seed26_terrain (control/features.h)
//   mirrored = false
//
//   [weights]
//   count = 3948
//   values = [                      # the genome, in the layout of control/network.h
//     # layer 1: 74 neurons x 26 inputs, one line per neuron
//     0.125, -1.5e-07, ...,
//     # layer 1: 74 biases
//     ...
//   ]
//
// A second kind, a learned Q-network's greedy policy (control/q_policy.h), says so in a `kind`
// line after the format and has a [qnet] table in place of [network]; its weights are the
// Q-network's, in the same layout, and the same checksum rule applies:
//
//   format = 1
//   kind = "qnet"
//   checksum = "fnv1a64:..."
//   [robot] ...
//   [qnet]
//   layers = [39, 74, 1]            # optional: features + one action per joint, hidden..., 1
//   hidden = [74]
//   activation = "tanh"
//   features = "seed26"
//   stiffness = 0.5                 # and the greedy ascent's keys (control/q_policy.h)
//   ascent_restarts = 4
//   ascent_steps = 10
//   ascent_rate = 0.25
//   ascent_seed = 1
//   [weights] ...
//
// A third, a learned tree Q function's greedy policy (control/tree_q.h), has kind "qtree", a
// [qtree] table (features, stiffness, action_samples, action_seed) and a [trees] table in place
// of [weights]: the TreeModel's fields as arrays (a leaf's values decimal, as weights are):
//
//   kind = "qtree"
//   [qtree] ...
//   [trees]
//   inputs = 16
//   base = 0.5
//   linear_leaves = true
//   float_splits = false
//   roots = [0]
//   feature = [3, -1, -1]           # per node; -1: a leaf
//   threshold = [0.25, 0.0, 0.0]
//   left = [1, 0, 1]                # a leaf's: its leaf index
//   right = [2, 0, 0]
//   leaf_values = [ ... ]           # per leaf: a weight per input and an intercept, or one value
//
// A file without a kind line is an evolved network's ("network"), read exactly as before the
// kinds existed.
//
// Weights are written in decimal in the shortest form that reads back to the same double, so
// they round-trip bit for bit. Non-finite weights are refused.
//
// The checksum is of the file's bytes without the checksum line (util/hash.h), so any change
// after saving, a flipped bit in a weight, another activation or mirrored flag, even a comment,
// is refused when the file is read. A file edited on purpose is accepted once its checksum line
// is removed; saving it again gives it a new one.
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "control/controller.h"
#include "control/error.h"
#include "control/q_policy.h"
#include "control/tree_q.h"
#include "robots/description.h"

namespace gaitlab {

inline constexpr int kControllerFormatVersion = 1;

// What a controller file holds: an evolved network (control/controller.h) or a learned
// Q-network's greedy policy (control/q_policy.h), or a learned tree Q function's
// (control/tree_q.h).
enum class ControllerKind { kNetwork, kQNet, kQTree };

struct ControllerFile {
  ControllerKind kind = ControllerKind::kNetwork;
  ControllerSpec spec;    // kNetwork
  QPolicySpec qnet;       // kQNet
  QTreePolicySpec qtree;  // kQTree
  TreeModel trees;        // kQTree
  std::string robot_name;
  std::uint64_t robot_hash = 0;
  // The robot's joint kinds in its joint order (joint_layout), "" for revolute joints only:
  // written as [robot] joints when the robot has a prismatic joint, and a file without it was
  // made for revolute joints only (every robot before prismatic joints existed).
  std::string joint_layout;
  std::vector<double> weights;
  // The full network shape {inputs, hidden..., outputs}. Optional when saving (written and
  // checked against the weight count when set); always filled by loading.
  std::vector<int> layers = {};
};

// One letter per joint in the description's order, r revolute, p passive prismatic, a actuated
// prismatic; "" when every joint is revolute.
std::string joint_layout(const RobotDescription& robot);

// Everything needed to save `controller`, which was built for `robot`.
ControllerFile make_controller_file(const Controller& controller, const RobotDescription& robot);
// The same for a Q-network policy of `spec` and `weights` (control/q_network.h's layout) for
// `robot` (kind kQNet).
ControllerFile make_controller_file(const QPolicySpec& spec, std::span<const double> weights,
                                    const RobotDescription& robot);

// The same for a tree policy of `spec` and `trees` for `robot` (kind kQTree).
ControllerFile make_controller_file(const QTreePolicySpec& spec, TreeModel trees,
                                    const RobotDescription& robot);

// Writes atomically: a temporary file in the same directory, flushed and fsync'ed, then
// renamed over `path`, so a reader never sees half a file. Throws ControllerError naming the
// file (and leaves no temporary behind) on any failure or a non-finite weight.
void save_controller(const std::filesystem::path& path, const ControllerFile& file);

// Reads and checks a controller file for `robot`. Throws ControllerError, one line starting
// with the path, when the file cannot be read (util/read_file.h: a regular file of at most
// kTextFileLimit bytes), is not valid TOML (truncated, corrupt), has an unknown format
// version, misses a key or has a bad value, does not match its checksum, was made for another
// robot (name or hash differ), or holds the wrong number of weights for the network it
// describes.
ControllerFile load_controller(const std::filesystem::path& path, const RobotDescription& robot);
// The same from a file's text (a copy sent or kept elsewhere); `source` names it in messages.
ControllerFile parse_controller(std::string_view text, const std::string& source,
                                const RobotDescription& robot);
// load_controller's checks of a file read from `name` against `robot`.
ControllerFile checked_for_robot(ControllerFile file, const std::string& name,
                                 const RobotDescription& robot);

// Reads a controller file without checking it against a robot (for tools that inspect one).
// `layers` is filled only if the file has it.
ControllerFile read_controller_file(const std::filesystem::path& path);
// The file's bytes, unchecked (ControllerError "PATH:1:1: file: ..." when it cannot be read).
std::string read_controller_text(const std::filesystem::path& path);
// The same from a file's text; `source` names it in messages.
ControllerFile parse_controller_file(std::string_view text, const std::string& source);

// Builds a controller from a loaded file of kind kNetwork: Controller(robot, file.spec) with the
// file's weights. A Q-network file throws ControllerError (make_policy takes either).
Controller make_controller(const ControllerFile& file, const RobotDescription& robot);

// The policy of a loaded file of any kind: a Controller, a QPolicy or a QTreePolicy.
std::unique_ptr<Policy> make_policy(const ControllerFile& file, const RobotDescription& robot);

}  // namespace gaitlab
