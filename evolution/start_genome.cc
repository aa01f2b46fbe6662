#include "evolution/start_genome.h"

#include <cmath>
#include <numbers>
#include <string>

#include "control/controller_file.h"
#include "control/error.h"
#include "control/network.h"
#include "util/format.h"

namespace gaitlab {

namespace {

// "[26, 74, 26] sigmoid seed26", and " mirrored" when it is.
std::string network_text(const RobotDescription& robot, const ControllerSpec& spec) {
  std::string out = "[";
  for (int size : network_shape(robot, spec)) {
    out += (out.size() > 1 ? ", " : "") + std::to_string(size);
  }
  out +=
      "] " + std::string(to_string(spec.activation)) + " " + std::string(to_string(spec.features));
  if (spec.clock_period > 0.0) out += " clock " + format_double(spec.clock_period) + " s";
  return spec.mirrored ? out + " mirrored" : out;
}

// [algorithm] clock_basis's start genome (start_genome.h).
Genome oscillator_bank(const AlgorithmConfig& algorithm, const ControllerSpec& network,
                       const RobotDescription& robot) {
  const auto fail = [](const std::string& why) {
    throw ConfigError("algorithm: clock_basis: " + why);
  };
  if (!algorithm.start_from.empty())
    fail("starts the genome itself; it cannot take start_from too");
  if (!(network.clock_period > 0.0))
    fail("needs a network with a clock ([network] clock_period > 0)");
  if (network.hidden.empty()) fail("needs a hidden layer");
  const std::vector<int> shape = network_shape(robot, network);
  Genome genome(network_parameter_count(shape), 0.0);
  // The first layer's weight matrix comes first, row i the weights into hidden unit i; the
  // clock's sine and cosine are the last two inputs (control/features.h).
  const int inputs = shape[0];
  const int hidden = shape[1];
  for (int i = 0; i < hidden; ++i) {
    const double shift = 2.0 * std::numbers::pi * i / hidden;
    const auto row = static_cast<std::size_t>(i) * static_cast<std::size_t>(inputs);
    genome[row + static_cast<std::size_t>(inputs - 2)] = algorithm.clock_basis * std::cos(shift);
    genome[row + static_cast<std::size_t>(inputs - 1)] = algorithm.clock_basis * std::sin(shift);
  }
  return genome;
}

}  // namespace

std::filesystem::path start_genome_path(const AlgorithmConfig& algorithm,
                                        const std::filesystem::path& config_dir) {
  if (algorithm.start_from.empty()) return {};
  const std::filesystem::path path(algorithm.start_from);
  return path.is_absolute() ? path : config_dir / path;
}

Genome read_start_genome(const AlgorithmConfig& algorithm, const ControllerSpec& network,
                         const std::filesystem::path& config_dir, const RobotDescription& robot) {
  if (algorithm.clock_basis > 0.0) return oscillator_bank(algorithm, network, robot);
  if (algorithm.start_from.empty()) return {};
  const std::filesystem::path path = start_genome_path(algorithm, config_dir);
  ControllerFile file = load_controller(path, robot);
  if (!(file.spec == network)) {
    throw ControllerError(path.string() + ": network " + network_text(robot, file.spec) +
                          ", but the config's [network] is " + network_text(robot, network));
  }
  return std::move(file.weights);
}

}  // namespace gaitlab
