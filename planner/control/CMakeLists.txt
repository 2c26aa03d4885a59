add_library(cosmik_control STATIC brake_plan.cpp plan.cpp plan_follower.cpp replan_start.cpp)
target_include_directories(cosmik_control PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(cosmik_control PUBLIC cosmik_model Eigen3::Eigen)
