// An evolution config small enough that a whole run takes about a second: pool 8, 1.5 s
// episodes, a small network, the stage switch at generation 3 so both stages run. Shared by
// the evolve and report tests.
#pragma once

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

}  // namespace gaitlab::testing
