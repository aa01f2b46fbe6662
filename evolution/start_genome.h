// The start genome of a new run: the weights of the controller file `[algorithm] start_from`
// names (evolution/config.h, AlgorithmConfig::start_from).
#pragma once

#include <filesystem>

#include "control/controller.h"
#include "evolution/config.h"
#include "evolution/optimizer.h"
#include "robots/description.h"

namespace gaitlab {

// The file start_from names, a relative path taken from `config_dir` (the config file's
// folder); empty when start_from is "".
std::filesystem::path start_genome_path(const AlgorithmConfig& algorithm,
                                        const std::filesystem::path& config_dir);

// The weights of that file, or an empty genome when start_from is "". The file must be a
// controller for `robot` (load_controller's checks and one-line errors) with the config's
// network; otherwise throws ControllerError "PATH: why".
Genome read_start_genome(const AlgorithmConfig& algorithm, const ControllerSpec& network,
                         const std::filesystem::path& config_dir, const RobotDescription& robot);

}  // namespace gaitlab
