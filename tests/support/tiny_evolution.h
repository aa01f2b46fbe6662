// An evolution config small enough that a whole run takes about a second: pool 8, 1.5 s
// episodes, a small network, the stage switch at generation 3 so both stages run. Shared by
// the evolve and report tests. The same run with each of the other optimizers: 8 samples per
// generation as well.
#pragma once

#include <string>
#include <string_view>

namespace gaitlab::testing {

constexpr const char* kTinyEvolutionConfig = R"(seed = 3
generations = 8
[algorithm]
pool = 8
elite = 2
mutated = 6
sigma = 0.1
[fitness]
stand_generations = 3
[episode]
seconds = 1.5
[network]
hidden = [8]
)";

// The [algorithm] tables of the tiny run for each optimizer's name.
constexpr const char* kTinySepCmaesAlgorithm = R"([algorithm]
name = "sep-cmaes"
lambda = 8
step_size = 0.1
)";
constexpr const char* kTinyOpenAiEsAlgorithm = R"([algorithm]
name = "openai-es"
population = 8
noise_sigma = 0.1
learning_rate = 0.05
)";

// The tiny config with the optimizer `algorithm` ("simple", "sep-cmaes", "openai-es").
inline std::string tiny_evolution_config(std::string_view algorithm) {
  std::string text = kTinyEvolutionConfig;
  if (algorithm == "simple") return text;
  const std::size_t from = text.find("[algorithm]"), to = text.find("[fitness]");
  return text.replace(from, to - from,
                      algorithm == "sep-cmaes" ? kTinySepCmaesAlgorithm : kTinyOpenAiEsAlgorithm);
}

}  // namespace gaitlab::testing
