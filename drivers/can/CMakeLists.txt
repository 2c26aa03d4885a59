# cosmik_can: CAN frame type, the CanBus seam and its three transports
# (SocketCAN, UDP-loopback development fallback, in-process test medium), the receive filter
# they share, and the one-master-per-bus lock.
add_library(cosmik_can
  can_frame.cpp
  receive_filter.cpp
  can_error.cpp
  bus_counters.cpp
  socket_util.cpp
  socketcan_bus.cpp
  loopback_datagram.cpp
  loopback_bus.cpp
  inprocess_bus.cpp
  bus_master_lock.cpp)
target_include_directories(cosmik_can PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(cosmik_can PUBLIC Threads::Threads)
target_compile_features(cosmik_can PUBLIC cxx_std_20)
