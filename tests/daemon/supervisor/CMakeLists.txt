# The last known pose: its file, and cosmikd's keeping of it (the pose tap's allocation proof
# links the counting operator new).
cosmik_add_test(last_pose_test
  SOURCES last_pose_test.cpp last_pose_keeper_test.cpp
  LIBS cosmik_daemon cosmik_test_allocation_counter)
