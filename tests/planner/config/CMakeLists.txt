cosmik_add_test(yaml_map_config_test
  SOURCES yaml_map_test.cpp
  LIBS cosmik_yaml_map)
