cosmik_add_test(daemon_config_test
  SOURCES daemon_config_test.cpp
  LIBS cosmik_daemon)
