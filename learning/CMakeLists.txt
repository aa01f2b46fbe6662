# Q-learners on the one episode loop's per-step hook (control/episode.h). The greedy policies they
# learn are control's (control/q_policy.h, control/tree_q.h). xgboost is linked here only, for
# learning/xgboost_fit.cc: control/ runs the trees it fits without it.
add_library(gaitlab_learning
  checkpoint.cc
  config.cc
  model_tree.cc
  q_agent.cc
  q_learner.cc
  q_tree.cc
  replay_buffer.cc
  run.cc
  xgboost_fit.cc
)
target_link_libraries(gaitlab_learning PUBLIC gaitlab_control gaitlab_physics gaitlab_robots gaitlab_util
                      PRIVATE tomlplusplus::tomlplusplus gaitlab_xgboost nlohmann_json::nlohmann_json)
