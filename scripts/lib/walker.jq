# The walker check, on one row of `evaluate --json` (one engine, one anchoring
# setting, a 40 s episode): the feet change places at least 20 times, the centre of mass goes at
# least 10 m, the head stays high at least 39 s, the feet slide (while loaded) less than 5% of
# the distance walked, and the physics did not blow up. Used by scripts/campaign,
# scripts/recipe and scripts/ship-walkers:  jq -L scripts/lib 'include "walker"; ... walker ...'

# The walker check without the slide: a gait that walks, however much its feet slide (what the
# first stage of scripts/recipe asks).
def gait:
  .foot_changes >= 20 and .distance_m >= 10 and .head_high_s >= 39 and (.failed | not);

def walker:
  gait and .foot_slip_m < 0.05 * .distance_m;

# On all of evaluate's rows of one controller (every engine, anchoring off and on): a walker on
# every engine with its feet free and on the home engine with them anchored too.
def walks_everywhere($home):
  [.[] | select(.anchoring == false or .backend == $home) | walker] | all;
