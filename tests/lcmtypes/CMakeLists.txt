find_package(OpenSSL REQUIRED COMPONENTS Crypto)
cosmik_add_test(lcmtypes_test
  SOURCES message_roundtrip_test.cpp wire_check_test.cpp pubsub_netns_test.cpp operator_mac_test.cpp
  LIBS cosmik_lcmtypes cosmik_operator_mac OpenSSL::Crypto cosmik_test_private_netns)
