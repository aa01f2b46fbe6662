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
//
// With [algorithm] clock_basis = G > 0 instead (a network with a clock, no start_from, at
// least one hidden layer): a bank of oscillators. Hidden unit i of the first hidden layer (of
// H) takes G cos(2 pi i / H) from the clock's sine input and G sin(2 pi i / H) from its cosine
// input, so it computes sigmoid(G sin(phase + 2 pi i / H)): H waves of the clock's period,
// evenly shifted in phase. Every other weight is 0, so the outputs are 0.5 (each spring holds
// the standing pose) and the network stands; but any change of a weight from these units to an
// output swings that joint's spring with the clock, in a phase that weight's unit sets. From
// random weights (the paper's init) the clock's effect on an output passes through two layers
// of small weights and is close to nothing: evolution would first have to grow the rhythm.
// Throws ConfigError when clock_basis is set without a clock, with start_from, or without a
// hidden layer.
Genome read_start_genome(const AlgorithmConfig& algorithm, const ControllerSpec& network,
                         const std::filesystem::path& config_dir, const RobotDescription& robot);

}  // namespace gaitlab
