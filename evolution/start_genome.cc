#include "evolution/start_genome.h"

#include <string>

#include "control/controller_file.h"
#include "control/error.h"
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

}  // namespace

std::filesystem::path start_genome_path(const AlgorithmConfig& algorithm,
                                        const std::filesystem::path& config_dir) {
  if (algorithm.start_from.empty()) return {};
  const std::filesystem::path path(algorithm.start_from);
  return path.is_absolute() ? path : config_dir / path;
}

Genome read_start_genome(const AlgorithmConfig& algorithm, const ControllerSpec& network,
                         const std::filesystem::path& config_dir, const RobotDescription& robot) {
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
