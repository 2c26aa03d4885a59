cosmik_add_test(body_model_test
  SOURCES capsule_builder_test.cpp keypoint_frame_test.cpp body_model_yaml_test.cpp
  LIBS cosmik_body_model)

# The zero-allocation proof replaces the global operator new, so it gets its own executable.
cosmik_add_test(body_model_alloc_test
  SOURCES capsule_builder_alloc_test.cpp
  LIBS cosmik_body_model cosmik_test_allocation_counter)
