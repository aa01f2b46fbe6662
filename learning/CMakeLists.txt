# Q-learners on the one episode loop's per-step hook (control/episode.h). The greedy policy they
# learn, its network and its action ascent are control's (control/q_policy.h).
add_library(gaitlab_learning
  checkpoint.cc
  config.cc
  gradient_step.cc
  q_agent.cc
  q_learner.cc
  replay_buffer.cc
  run.cc
)
target_link_libraries(gaitlab_learning PUBLIC gaitlab_control gaitlab_physics gaitlab_robots gaitlab_util
                      PRIVATE tomlplusplus::tomlplusplus)
