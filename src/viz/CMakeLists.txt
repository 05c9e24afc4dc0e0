# Core module 'viz': see include/humanoid_mldof/viz/.
humanoid_mldof_core_library(viz SOURCES canvas.cpp LINK Eigen3::Eigen ${CAIRO_LIBRARIES})
target_include_directories(humanoid_mldof_viz SYSTEM PUBLIC ${CAIRO_INCLUDE_DIRS})
