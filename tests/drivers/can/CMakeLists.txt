# Tests for drivers/can. SocketCAN tests skip (with the reason) on kernels without PF_CAN.
cosmik_add_test(can_frame_test SOURCES can_frame_test.cpp LIBS cosmik_can)
cosmik_add_test(can_error_test SOURCES can_error_test.cpp LIBS cosmik_can)
cosmik_add_test(can_bus_semantics_test SOURCES bus_semantics_test.cpp LIBS cosmik_can)
cosmik_add_test(can_loopback_bus_test SOURCES loopback_bus_test.cpp LIBS cosmik_can)
cosmik_add_test(can_loopback_datagram_test SOURCES loopback_datagram_test.cpp LIBS cosmik_can)
cosmik_add_test(can_inprocess_bus_test SOURCES inprocess_bus_test.cpp LIBS cosmik_can)
cosmik_add_test(can_socketcan_bus_test SOURCES socketcan_bus_test.cpp LIBS cosmik_can)
cosmik_add_test(can_no_allocation_test SOURCES no_allocation_test.cpp LIBS cosmik_can cosmik_motor cosmik_test_allocation_counter)
