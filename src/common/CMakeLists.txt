# Core module 'common': the vocabulary shared by planning, collision and walking (angles, planar
# poses, walking commands, step limits, body parts) and the one YAML reading layer
# (see include/humanoid_mldof/common/).
humanoid_mldof_core_library(common
  SOURCES yaml_reader.cpp step_limits.cpp body_part.cpp
  LINK yaml-cpp)
